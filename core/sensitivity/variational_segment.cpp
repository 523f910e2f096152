#include "core/sensitivity/variational_segment.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "core/sim/rk54_pairs.hpp"

namespace stepsynth {
namespace {

/// The interpolation points of a step within [p[q].t, p[q+1].t]: those two,
/// then the nearest others outwards, each at least a quarter of the
/// bracket's length from the last one taken on its side.
int ChooseStencil(const std::vector<JacobianPoint>& p, std::size_t q, int wanted, std::size_t* stencil) {
  const double h = p[q + 1].t - p[q].t, min_gap = 0.25 * h;
  int count = 0;
  stencil[count++] = q;
  stencil[count++] = q + 1;
  double left_edge = p[q].t, right_edge = p[q + 1].t;
  std::ptrdiff_t l = static_cast<std::ptrdiff_t>(q) - 1;
  std::size_t r = q + 2;
  while (count < wanted) {
    // Skip the points too close to the side's last one taken.
    while (l >= 0 && left_edge - p[l].t < min_gap) --l;
    while (r < p.size() && p[r].t - right_edge < min_gap) ++r;
    const bool has_l = l >= 0, has_r = r < p.size();
    if (!has_l && !has_r) break;
    if (has_l && (!has_r || left_edge - p[l].t <= p[r].t - right_edge)) {
      stencil[count++] = static_cast<std::size_t>(l);
      left_edge = p[l].t;
      --l;
    } else {
      stencil[count++] = r;
      right_edge = p[r].t;
      ++r;
    }
  }
  return count;
}

using Square = Eigen::Matrix<double, kStateSize, kStateSize>;

/// The classic RK4's solution weights (its nodes and stage weights are
/// written out in Rk4StructuredStep).
constexpr double kRk4B[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};

/// Two columns of S side by side, one in each lane: GCC's and Clang's vector
/// extension, whose arithmetic is element by element (SSE2's mulpd and addpd
/// here, no fused multiply-add without -mfma), so each lane's sums are the
/// scalar ones to the bit.
typedef double Lanes __attribute__((vector_size(2 * sizeof(double))));

/// One RK4 step of every active column of S where A and B have the rigid
/// model's shape (IntegrateVariationalSegment: `kinematic`, `b_kinematic`):
/// A's positions' rows hold a(r, 4 + r) alone and B's are 0, A's other rows
/// read columns C0..7 (C0 = 2 where f reads neither x nor z, else 0).
/// `a_of[st]`, `b_of[st]` are stage st's A and B. Every entry is summed in
/// the order the general path sums it (Eigen's lazy product column by column,
/// the stages' and the solution's weights in stage order): the same bits,
/// two columns at a time, without the general path's per-column set-up
/// (Eigen's dynamic blocks and the tableau's zero tests).
template <int C0>
void Rk4StructuredStep(const Square* const a_of[4], const SensitivityMatrix* const b_of[4], double h,
                       const std::vector<Eigen::Index>& columns, SensitivityMatrix& s) {
  constexpr int kRows = kStateSize - 4;  // the rows A reads the state in: 4..kStateSize-1
  // ss = s0 + stage_step[st] k[st - 1]: RK4's stage weights 1/2, 1/2, 1, formed as the general path forms h a.
  const double stage_step[4] = {0.0, h * 0.5, h * 0.5, h * 1.0};
  const double solution_step[4] = {h * kRk4B[0], h * kRk4B[1], h * kRk4B[2], h * kRk4B[3]};
  // The stages' A entries, each in both lanes (column-major: a(r, c) at c * kStateSize + r).
  Lanes diag[4][4], dyn[4][8][kRows];
  for (int st = 0; st < 4; ++st) {
    const double* a = a_of[st]->data();
    for (int r = 0; r < 4; ++r) diag[st][r] = Lanes{a[(4 + r) * kStateSize + r], a[(4 + r) * kStateSize + r]};
    for (int c = C0; c < 8; ++c)
      for (int i = 0; i < kRows; ++i) dyn[st][c][i] = Lanes{a[c * kStateSize + 4 + i], a[c * kStateSize + 4 + i]};
  }
  for (std::size_t pair = 0; pair < columns.size(); pair += 2) {
    // An odd last column shares its pair with a copy of itself (written once).
    const Eigen::Index c0 = columns[pair], c1 = pair + 1 < columns.size() ? columns[pair + 1] : c0;
    double* const out0 = s.col(c0).data();
    double* const out1 = s.col(c1).data();
    Lanes s0[kStateSize];
    for (int i = 0; i < kStateSize; ++i) s0[i] = Lanes{out0[i], out1[i]};
    Lanes k[4][kStateSize];
    for (int st = 0; st < 4; ++st) {
      Lanes ss[kStateSize];
      if (st == 0) {
        for (int i = 0; i < kStateSize; ++i) ss[i] = s0[i];
      } else {
        const Lanes w = {stage_step[st], stage_step[st]};
        for (int i = 0; i < kStateSize; ++i) ss[i] = s0[i] + w * k[st - 1][i];
      }
      for (int r = 0; r < 4; ++r) k[st][r] = diag[st][r] * ss[4 + r];
      Lanes acc[kRows];
      for (int i = 0; i < kRows; ++i) acc[i] = dyn[st][C0][i] * ss[C0];
      for (int c = C0 + 1; c < 8; ++c)
        for (int i = 0; i < kRows; ++i) acc[i] = dyn[st][c][i] * ss[c] + acc[i];
      const double* b0 = b_of[st]->col(c0).data();
      const double* b1 = b_of[st]->col(c1).data();
      for (int i = 0; i < kRows; ++i) k[st][4 + i] = acc[i] + Lanes{b0[4 + i], b1[4 + i]};
    }
    for (int i = 0; i < kStateSize; ++i) {
      Lanes v = s0[i];
      for (int st = 0; st < 4; ++st) v = v + Lanes{solution_step[st], solution_step[st]} * k[st][i];
      out0[i] = v[0];
      out1[i] = v[1];
    }
  }
}

}  // namespace

void IntegrateVariationalSegment(const std::vector<JacobianPoint>& points, const std::vector<double>& times,
                                 int interpolation_points, SensitivityMatrix& s, std::vector<SensitivityMatrix>& s_at,
                                 SegmentScheme scheme) {
  if (interpolation_points < 2 || interpolation_points > 8)
    throw std::invalid_argument("SensitivityOptions::interpolation_points must be in [2, 8], got " +
                                std::to_string(interpolation_points));
  for (std::size_t j = 1; j < times.size(); ++j)
    if (!(times[j] > times[j - 1]))
      throw std::invalid_argument("IntegrateVariationalSegment: the step times must be strictly increasing");
  s_at.resize(times.size());  // the entries' storage is kept from a previous call (same size: no allocation)
  if (times.empty()) return;
  s_at[0] = s;
  if (times.size() == 1) return;
  if (points.size() < 2 || points.front().t != times.front() || points.back().t != times.back())
    throw std::invalid_argument("IntegrateVariationalSegment: the Jacobians must include both ends of the segment");
  // The scheme's tableau: nodes c, stage weights a (row i: stages 0..i-1), solution weights b.
  static constexpr double kRk4C[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double kRk4A[4][3] = {{}, {0.5}, {0.0, 0.5}, {0.0, 0.0, 1.0}};
  const bool rk4 = scheme == SegmentScheme::kRungeKutta4;
  const int stages = rk4 ? 4 : 6;
  const double* c = rk4 ? kRk4C : rk54::DormandPrinceStages::c;
  const auto stage_weight = [rk4](int st, int r) {
    return rk4 ? kRk4A[st][r] : rk54::DormandPrinceStages::a[st][r];
  };
  const double* b = rk4 ? kRk4B : rk54::DormandPrinceStages::b;
  const Eigen::Index n = s.cols();
  // The columns of A that are nonzero somewhere: the product skips the rest.
  Eigen::Index used = 0;
  for (const JacobianPoint& p : points)
    for (Eigen::Index col = kStateSize - 1; col >= used; --col)
      if (!p.a.col(col).isZero(0.0)) {
        used = col + 1;
        break;
      }
  // The product's shape (exact zeros skipped, so the same sums):
  // `kinematic`, if rows 0..3 of A are zero but at (i, 4 + i) at every point
  // (the positions' rows, dq/dt = q'); `first`, the first column nonzero
  // somewhere (2 where f reads neither x nor z: rhs_structure.hpp).
  Eigen::Index first = used;
  bool kinematic = kStateSize >= 8 && used <= 8;
  for (const JacobianPoint& p : points) {
    for (Eigen::Index col = 0; col < first; ++col)
      if (!p.a.col(col).isZero(0.0)) {
        first = col;
        break;
      }
    for (int r = 0; r < 4 && kinematic; ++r)
      for (int col = 0; col < kStateSize; ++col)
        if (col != 4 + r && p.a(r, col) != 0.0) kinematic = false;
  }
  // `b_kinematic`, if rows 0..3 of B are 0 at every point (no parameter
  // enters dq/dt = q'): those rows of B are not added.
  bool b_kinematic = kStateSize >= 8;
  for (const JacobianPoint& p : points)
    if (b_kinematic && !p.b.topRows(4).isZero(0.0)) b_kinematic = false;
  // A key whose S is 0 at the segment's start and whose B is 0 at every
  // point keeps S = 0 over the segment (A 0 + 0 = 0 exactly): its column is
  // not stepped (a step's height or gap, the tyre friction before a wheel
  // meets the step, a profile level before its knots).
  std::vector<char> active(static_cast<std::size_t>(n), 1);
  for (Eigen::Index col = 0; col < n; ++col) {
    bool zero = s.col(col).isZero(0.0);
    for (std::size_t i = 0; zero && i < points.size(); ++i) zero = points[i].b.col(col).isZero(0.0);
    if (zero) active[static_cast<std::size_t>(col)] = 0;
  }
  std::vector<Eigen::Index> active_columns;
  for (Eigen::Index col = 0; col < n; ++col)
    if (active[static_cast<std::size_t>(col)]) active_columns.push_back(col);
  // Per step: each stage's A and B (a Jacobian point's own, or the
  // interpolant's at each distinct stage time: RK4's midpoint, or
  // Dormand-Prince's four inner nodes, and the ends too where the Jacobians
  // are taken every `stride` steps), then every column of S
  // (one key) stepped through the stages on fixed-size vectors, which the
  // compiler keeps in registers (the products on blocks of S's dynamic
  // columns spent most of their time in loop set-up: docs/sensitivities.md,
  // "Cost"). Each entry is summed in the same order as before: the same bits.
  using Column = Eigen::Matrix<double, kStateSize, 1>;
  constexpr int kMaxInterpolated = 6;  // distinct stage times of a step off the Jacobian points (at most one per stage)
  Square as[kMaxInterpolated];
  SensitivityMatrix bs[kMaxInterpolated];
  for (SensitivityMatrix& m : bs) m.resize(kStateSize, n);
  const Square* a_of[6];
  const SensitivityMatrix* b_of[6];
  std::size_t stencil[8];
  std::size_t q = 0;  // points[q].t <= times[j] < points[q + 1].t
  int count = 0;
  for (std::size_t j = 0; j + 1 < times.size(); ++j) {
    const double t0 = times[j], h = times[j + 1] - t0;
    const std::size_t q_before = q;
    while (q + 2 < points.size() && points[q + 1].t <= t0) ++q;
    if (points[q].t > t0 || points[q + 1].t < times[j + 1])
      throw std::invalid_argument("IntegrateVariationalSegment: a Jacobian point is not a step time");
    if (j == 0 || q != q_before) count = ChooseStencil(points, q, interpolation_points, stencil);
    int interpolated = 0;
    double interpolated_at[kMaxInterpolated];
    for (int st = 0; st < stages; ++st) {
      const double ts = st == stages - 1 ? times[j + 1] : t0 + c[st] * h;
      // A stage on a Jacobian point takes that point's own Jacobians.
      const JacobianPoint* at_point = ts == points[q].t ? &points[q] : ts == points[q + 1].t ? &points[q + 1] : nullptr;
      if (at_point) {
        a_of[st] = &at_point->a;
        b_of[st] = &at_point->b;
        continue;
      }
      int slot = 0;
      while (slot < interpolated && interpolated_at[slot] != ts) ++slot;
      if (slot == interpolated) {
        if (slot == kMaxInterpolated) throw std::logic_error("IntegrateVariationalSegment: too many stage times");
        interpolated_at[interpolated++] = ts;
        Square& ai = as[slot];
        SensitivityMatrix& bi = bs[slot];
        ai.setZero();
        bi.setZero();
        for (int l = 0; l < count; ++l) {
          const JacobianPoint& pl = points[stencil[l]];
          double w = 1.0;
          for (int m = 0; m < count; ++m)
            if (m != l) w *= (ts - points[stencil[m]].t) / (pl.t - points[stencil[m]].t);
          if (kinematic && first >= 2) {  // the entries that are not 0 (the others stay 0, as summed)
            for (int r = 0; r < 4; ++r) ai(r, 4 + r) += w * pl.a(r, 4 + r);
            ai.template block<kStateSize - 4, 6>(4, 2) += w * pl.a.template block<kStateSize - 4, 6>(4, 2);
          } else {
            ai.leftCols(used) += w * pl.a.leftCols(used);
          }
          for (Eigen::Index col = 0; col < n; ++col) {
            if (!active[static_cast<std::size_t>(col)]) continue;
            if (b_kinematic) bi.col(col).template tail<kStateSize - 4>() += w * pl.b.col(col).template tail<kStateSize - 4>();
            else bi.col(col) += w * pl.b.col(col);
          }
        }
      }
      a_of[st] = &as[slot];
      b_of[st] = &bs[slot];
    }
    if (rk4 && kinematic && b_kinematic) {
      if (first >= 2) Rk4StructuredStep<2>(a_of, b_of, h, active_columns, s);
      else Rk4StructuredStep<0>(a_of, b_of, h, active_columns, s);
      s_at[j + 1] = s;
      continue;
    }
    for (Eigen::Index col = 0; col < n; ++col) {
      if (!active[static_cast<std::size_t>(col)]) continue;
      Column k[6];
      const Column s0 = s.col(col);
      for (int st = 0; st < stages; ++st) {
        Column ss = s0;
        for (int r = 0; r < st; ++r)
          if (stage_weight(st, r) != 0.0) ss += (h * stage_weight(st, r)) * k[r];
        const Square& a_st = *a_of[st];
        // The rigid model's f reads y[0..7] (8 columns): a product of fixed
        // size there.
        if (kinematic && first >= 2) {
          for (int r = 0; r < 4; ++r) k[st](r) = a_st(r, 4 + r) * ss(4 + r);
          k[st].template tail<kStateSize - 4>().noalias() =
              a_st.template block<kStateSize - 4, 6>(4, 2).lazyProduct(ss.template segment<6>(2));
        } else if (kinematic) {
          for (int r = 0; r < 4; ++r) k[st](r) = a_st(r, 4 + r) * ss(4 + r);
          k[st].template tail<kStateSize - 4>().noalias() =
              a_st.template block<kStateSize - 4, 8>(4, 0).lazyProduct(ss.template head<8>());
        } else if (used == 8) {
          k[st].noalias() = a_st.template leftCols<8>().lazyProduct(ss.template head<8>());
        } else {
          k[st].noalias() = a_st.leftCols(used).lazyProduct(ss.head(used));
        }
        const auto b_col = b_of[st]->col(col);
        if (b_kinematic) k[st].template tail<kStateSize - 4>() += b_col.template tail<kStateSize - 4>();
        else k[st] += b_col;
      }
      Column s1 = s0;
      for (int st = 0; st < stages; ++st)
        if (b[st] != 0.0) s1 += (h * b[st]) * k[st];
      s.col(col) = s1;
    }
    s_at[j + 1] = s;
  }
}

}  // namespace stepsynth

#include "core/sensitivity/variational_segment.hpp"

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

}  // namespace

void IntegrateVariationalSegment(const std::vector<JacobianPoint>& points, const std::vector<double>& times,
                                 int interpolation_points, SensitivityMatrix& s, std::vector<SensitivityMatrix>& s_at) {
  if (interpolation_points < 2 || interpolation_points > 8)
    throw std::invalid_argument("SensitivityOptions::interpolation_points must be in [2, 8], got " +
                                std::to_string(interpolation_points));
  for (std::size_t j = 1; j < times.size(); ++j)
    if (!(times[j] > times[j - 1]))
      throw std::invalid_argument("IntegrateVariationalSegment: the step times must be strictly increasing");
  s_at.assign(times.size(), SensitivityMatrix());
  if (times.empty()) return;
  s_at[0] = s;
  if (times.size() == 1) return;
  if (points.size() < 2 || points.front().t != times.front() || points.back().t != times.back())
    throw std::invalid_argument("IntegrateVariationalSegment: the Jacobians must include both ends of the segment");
  const auto& c = rk54::DormandPrinceStages::c;
  const auto& a = rk54::DormandPrinceStages::a;
  const auto& b = rk54::DormandPrinceStages::b;
  const Eigen::Index n = s.cols();
  // The columns of A that are nonzero somewhere: the product skips the rest.
  Eigen::Index used = 0;
  for (const JacobianPoint& p : points)
    for (Eigen::Index col = kStateSize - 1; col >= used; --col)
      if (!p.a.col(col).isZero(0.0)) {
        used = col + 1;
        break;
      }
  Eigen::Matrix<double, kStateSize, kStateSize> as;
  SensitivityMatrix bs(kStateSize, n), ss(kStateSize, n);
  SensitivityMatrix k[6];
  for (auto& m : k) m.resize(kStateSize, n);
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
    for (int st = 0; st < 6; ++st) {
      const double ts = st == 5 ? times[j + 1] : t0 + c[st] * h;
      // A stage on a Jacobian point takes that point's own Jacobians.
      const JacobianPoint* at_point = ts == points[q].t ? &points[q] : ts == points[q + 1].t ? &points[q + 1] : nullptr;
      if (!at_point) {
        as.setZero();
        bs.setZero();
        for (int l = 0; l < count; ++l) {
          const JacobianPoint& pl = points[stencil[l]];
          double w = 1.0;
          for (int m = 0; m < count; ++m)
            if (m != l) w *= (ts - points[stencil[m]].t) / (pl.t - points[stencil[m]].t);
          as.leftCols(used) += w * pl.a.leftCols(used);
          bs += w * pl.b;
        }
      }
      const auto& a_st = at_point ? at_point->a : as;
      const SensitivityMatrix& b_st = at_point ? at_point->b : bs;
      ss = s;
      for (int r = 0; r < st; ++r)
        if (a[st][r] != 0.0) ss += (h * a[st][r]) * k[r];
      k[st].noalias() = a_st.leftCols(used).lazyProduct(ss.topRows(used));
      k[st] += b_st;
    }
    for (int st = 0; st < 6; ++st)
      if (b[st] != 0.0) s += (h * b[st]) * k[st];
    s_at[j + 1] = s;
  }
}

}  // namespace stepsynth

#include "optimize/ipopt_tnlp.hpp"

#include <algorithm>

namespace stepsynth::optimize {

using Ipopt::Index;
using Ipopt::Number;

namespace {

/// An evaluation with its exceptions as a refused point.
template <typename F>
bool Guarded(F&& f) {
  try {
    return f();
  } catch (...) {
    return false;
  }
}

}  // namespace

ScaledTnlp::ScaledTnlp(std::vector<double> lower, std::vector<double> upper, std::vector<double> u0, int m)
    : lower_(std::move(lower)), upper_(std::move(upper)), u0_(std::move(u0)), m_(m) {}

bool ScaledTnlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = this->n();
  m = m_;
  nnz_jac_g = n * m;  // dense
  nnz_h_lag = 0;      // limited-memory Hessian
  index_style = C_STYLE;
  return true;
}

bool ScaledTnlp::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) {
  std::copy(lower_.begin(), lower_.begin() + n, x_l);
  std::copy(upper_.begin(), upper_.begin() + n, x_u);
  std::fill(g_l, g_l + m, 0.0);   // g(x) >= 0
  std::fill(g_u, g_u + m, 2e19);  // > nlp_upper_bound_inf (1e19): no upper bound
  return true;
}

bool ScaledTnlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                                    bool init_lambda, Number*) {
  if (!init_x || init_z || init_lambda) return false;
  std::copy(u0_.begin(), u0_.begin() + n, x);
  return true;
}

bool ScaledTnlp::eval_f(Index, const Number* u, bool, Number& obj_value) {
  return Guarded([&] { return Objective(u, &obj_value); });
}

bool ScaledTnlp::eval_grad_f(Index, const Number* u, bool, Number* grad_f) {
  return Guarded([&] { return ObjectiveGradient(u, grad_f); });
}

bool ScaledTnlp::eval_g(Index, const Number* u, bool, Index, Number* g) {
  return Guarded([&] { return Constraints(u, g); });
}

bool ScaledTnlp::eval_jac_g(Index n, const Number* u, bool, Index m, Index, Index* iRow, Index* jCol,
                            Number* values) {
  if (!values) {
    Index k = 0;
    for (Index i = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        iRow[k] = i;
        jCol[k] = j;
      }
    }
    return true;
  }
  return Guarded([&] { return Jacobian(u, values); });
}

bool ScaledTnlp::intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number,
                                       Number, Number, Number, Index, const Ipopt::IpoptData*,
                                       Ipopt::IpoptCalculatedQuantities*) {
  iterations_ = iter;
  return Guarded([&] { return Continue(); });
}

void ScaledTnlp::finalize_solution(Ipopt::SolverReturn, Index n, const Number* u, const Number*, const Number*, Index,
                                   const Number*, const Number*, Number, const Ipopt::IpoptData*,
                                   Ipopt::IpoptCalculatedQuantities*) {
  if (u) solution_.assign(u, u + n);
}

}  // namespace stepsynth::optimize

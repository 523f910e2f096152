// The Ipopt problem of every stepsynth solve: n scaled variables
// u = x / scale in a box [lower, upper], m constraints g(u) >= 0 with no
// upper bound, a dense Jacobian and no Hessian (Ipopt's limited-memory
// quasi-Newton: IpoptSettings, optimize/ipopt_application.hpp). What differs
// between the back-end (finite differences, optimize/ipopt_backend.cpp) and
// the gradient polish (exact gradients in a trust region,
// optimize/ipopt_subsolve.cpp) is how a point and its derivatives are found:
// the derived class's four evaluations and its Continue.
//
// A false from an evaluation refuses the point: Ipopt's line search backs off
// (a shorter step). No exception leaves a callback (Ipopt would end with
// NonIpopt_Exception_Thrown): one thrown by an evaluation is a false.
// New it straight into an Ipopt::SmartPtr, never on the stack.
#pragma once

#include <vector>

#include <coin/IpTNLP.hpp>

namespace stepsynth::optimize {

class ScaledTnlp : public Ipopt::TNLP {
 public:
  /// lower, upper and u0 have n entries each, lower <= u0 <= upper.
  ScaledTnlp(std::vector<double> lower, std::vector<double> upper, std::vector<double> u0, int m);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* u, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* u, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* u, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* u, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* u,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  int iterations() const { return iterations_; }
  /// Ipopt's last iterate (scaled), empty before finalize_solution.
  const std::vector<double>& solution() const { return solution_; }

 protected:
  int n() const { return static_cast<int>(lower_.size()); }
  int m() const { return m_; }
  /// f(u); false refuses u.
  virtual bool Objective(const double* u, double* f) = 0;
  /// g(u), m values; false refuses u.
  virtual bool Constraints(const double* u, double* g) = 0;
  /// d f / d u, n values; false refuses u.
  virtual bool ObjectiveGradient(const double* u, double* grad) = 0;
  /// d g_i / d u_j at [i * n + j]; false refuses u.
  virtual bool Jacobian(const double* u, double* values) = 0;
  /// Called once per Ipopt iteration; false stops it (User_Requested_Stop).
  virtual bool Continue() = 0;

 private:
  std::vector<double> lower_, upper_, u0_;
  int m_ = 0;
  std::vector<double> solution_;
  int iterations_ = 0;
};

}  // namespace stepsynth::optimize

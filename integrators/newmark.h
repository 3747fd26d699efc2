// Newmark's method (beta, gamma) for M a = Q(t, q, v) on a small set of free
// coordinates, implicit: the generalized force is evaluated at the new state and the
// step is solved by Newton iterations on the new acceleration. No physics, no I/O.
//
//   q_{n+1} = q_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1})
//   v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})
//
// beta = 1/4, gamma = 1/2 (average acceleration) conserves the energy of a linear
// undamped system; gamma > 1/2 adds numerical damping of the high frequencies.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

namespace bt::integrators {

struct NewmarkParams {
  double beta = 0.25;  // (-) 0 <= beta <= 1/2
  double gamma = 0.5;  // (-) 1/2 <= gamma <= 1
};

// Throws std::invalid_argument when beta or gamma is outside the ranges above.
void check_params(const NewmarkParams& p);

// The explicit parts of the update (everything known at t_n). Convenience forms that
// return new vectors; NewmarkIntegrator evaluates the same formulas in place.
template <class V>
V newmark_predict_q(const V& q, const V& v, const V& a, double dt, const NewmarkParams& p) {
  return q + dt * v + (dt * dt * (0.5 - p.beta)) * a;
}
template <class V>
V newmark_predict_v(const V& v, const V& a, double dt, const NewmarkParams& p) {
  return v + (dt * (1.0 - p.gamma)) * a;
}
// The implicit parts: add the contribution of the new acceleration.
template <class V>
V newmark_correct_q(const V& q_pred, const V& a_new, double dt, const NewmarkParams& p) {
  return q_pred + (p.beta * dt * dt) * a_new;
}
template <class V>
V newmark_correct_v(const V& v_pred, const V& a_new, double dt, const NewmarkParams& p) {
  return v_pred + (p.gamma * dt) * a_new;
}

// The system being integrated: generalized forces on the free coordinates.
class NewmarkProblem {
 public:
  virtual ~NewmarkProblem() = default;
  // Writes Q(t, q, v). When dQ_dq and dQ_dv are non-null the problem may fill them
  // (n x n) and return true; returning false asks the integrator for finite
  // differences. Called several times per step with trial states.
  virtual bool force(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     Eigen::VectorXd& Q, Eigen::MatrixXd* dQ_dq, Eigen::MatrixXd* dQ_dv) = 0;
};

struct NewtonOptions {
  int max_iterations = 30;
  // Converged when |M a - Q|_inf <= abs_tol + rel_tol * max(|M a|_inf, |Q|_inf) ...
  double residual_rel_tol = 1e-10;
  double residual_abs_tol = 1e-9;  // (N or N m)
  // ... or when the last position update is at round-off level:
  // |dq_i| <= increment_rel_tol * (1 + |q_i|).
  double increment_rel_tol = 1e-13;
  // Relative size of the finite-difference perturbation of q (and v).
  double fd_rel_step = 1e-7;
};

struct NewmarkStepReport {
  int iterations = 0;     // Newton iterations (force evaluations excluding FD)
  double residual = 0.0;  // final |M a - Q|_inf
  bool converged = false;
  bool used_fd = false;  // the Jacobian came from finite differences
};

// Integrator for n free coordinates with a constant mass matrix. All buffers are sized
// at construction; initialize() and step() do not allocate.
class NewmarkIntegrator {
 public:
  NewmarkIntegrator(const Eigen::MatrixXd& mass, const NewmarkParams& params,
                    const NewtonOptions& newton = {});

  // Sets the state at t0 and the consistent initial acceleration M a0 = Q(t0, q0, v0).
  void initialize(NewmarkProblem& problem, double t0, const Eigen::VectorXd& q0,
                  const Eigen::VectorXd& v0);
  // Advances by dt. On non-convergence the state is still advanced to the last
  // iterate; the caller decides whether that is an error (report.converged).
  NewmarkStepReport step(NewmarkProblem& problem, double dt);

  int size() const { return static_cast<int>(q_.size()); }
  double t() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& a() const { return a_; }
  // Generalized force at the current state (from the last evaluation).
  const Eigen::VectorXd& Q() const { return Q_; }
  const NewmarkParams& params() const { return params_; }

 private:
  // Residual R(a) = M a - Q(q(a), v(a)) at the trial acceleration a_try_.
  double residual(NewmarkProblem& problem, double t, double dt, bool want_jacobian,
                  bool& have_jacobian);
  void fd_jacobian(NewmarkProblem& problem, double t, double dt);

  Eigen::MatrixXd M_;
  NewmarkParams params_;
  NewtonOptions newton_;
  double t_ = 0.0;
  Eigen::VectorXd q_, v_, a_, Q_;
  Eigen::VectorXd a_prev_;  // acceleration of the step before (predictor)
  bool have_prev_ = false;
  // Scratch (sized once).
  Eigen::VectorXd q_pred_, v_pred_, a_try_, q_try_, v_try_, R_, Q_try_, da_, R_fd_, Q_fd_, q_fd_,
      v_fd_;
  Eigen::MatrixXd K_, C_, J_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace bt::integrators

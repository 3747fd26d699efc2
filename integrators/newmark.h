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
  // Writes Q(t, q, v). Called one or more times per step with trial states. When a
  // step is accepted, the last call was at the accepted state or, on a linear step
  // (NewtonOptions), at a state whose force is within linear_step_factor times the
  // residual bound of it: a problem with history commits what it evaluated last,
  // without evaluating again.
  virtual void force(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     Eigen::VectorXd& Q) = 0;
  // dQ/dq and dQ/dv (n x n) at the state of the last force() call. Returns false when
  // the problem cannot form them: the integrator then uses finite differences.
  // Called only when Newton needs a new matrix (see NewtonOptions).
  virtual bool jacobian(Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dv) {
    (void)dQ_dq;
    (void)dQ_dv;
    return false;
  }
  // A reference magnitude per free coordinate (N, or N m for a rotation) for the
  // residual test at the state of the last force() call, e.g. the wheel load; zeros
  // leave the test relative to |M a| and |Q| alone.
  virtual void force_scale(Eigen::VectorXd& scale) { scale.setZero(); }
};

// Convergence of a step, tested on the last evaluated iterate a with R = M a - Q:
//  - residual: |R_i| <= abs_tol + rel_tol * max(s_i, |M a|_inf, |Q|_inf) for every i,
//    with s the problem's force_scale() (the rig: the wheel load, times the loaded radius
//    for the spin); the iterate is accepted as it is;
//  - linear step: |R_i| within 100 times that bound and, with a matrix J formed at a, the
//    correction da = -J^-1 R changes the force by |((M - J) da)_i| within
//    linear_step_factor times it (both: a kink between a and a + da, e.g. contact
//    onset, is not in J and must not be stepped over unseen); a + da is
//    accepted without evaluating there (its residual is second order in da, and the
//    evaluation at a stands for it);
//  - increment: the correction moves every q_i by at most increment_rel_tol (1 + |q_i|)
//    (round-off: nothing more to gain); the iterate is accepted as it is.
// The matrix is formed once per step, at the first iterate that fails the residual test,
// and reused (with Broyden's secant update when an iteration does not halve the
// residual); a new one is formed only when a full correction fails to reduce the
// residual. A finite-difference matrix (n evaluations, and one more at the accepted
// iterate) is first reused from the last step of the same dt: a new one is formed only
// when its full correction does not cut the residual tenfold (slower, a fresh
// matrix pays for itself).
struct NewtonOptions {
  int max_iterations = 30;
  double residual_rel_tol = 1e-10;
  double residual_abs_tol = 1e-9;  // (N or N m)
  double increment_rel_tol = 1e-13;
  // The linear step's force change may be this many times the residual bound: the
  // accepted state's own residual is second order; only the force the last evaluation
  // reports for it (and commits) is off by that change.
  double linear_step_factor = 10.0;
  // Reuse the matrix within a step (above); false: a new matrix at every iteration.
  bool reuse_jacobian = true;
  // Relative size of the finite-difference perturbation of q (and v).
  double fd_rel_step = 1e-7;
};

struct NewmarkStepReport {
  int iterations = 0;     // Newton iterations (corrections applied)
  int evaluations = 0;    // force() calls, finite-difference ones included
  int jacobians = 0;      // Newton matrices formed (analytic or finite differences)
  double residual = 0.0;  // final |M a - Q|_inf
  bool converged = false;
  bool used_fd = false;        // the Jacobian came from finite differences
  bool linear_accept = false;  // accepted on the linear step, not evaluated there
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
  double residual(NewmarkProblem& problem, double t, double dt, NewmarkStepReport& rep);
  // Forms and factors J = dR/da at a_try_ (the problem's last evaluation).
  void form_matrix(NewmarkProblem& problem, double t, double dt, NewmarkStepReport& rep);
  void fd_jacobian(NewmarkProblem& problem, double t, double dt, NewmarkStepReport& rep);
  bool residual_converged(NewmarkProblem& problem);
  bool increment_converged(double dt, double factor = 1.0) const;
  bool linear_step_converged() const;

  Eigen::MatrixXd M_;
  NewmarkParams params_;
  NewtonOptions newton_;
  double t_ = 0.0;
  Eigen::VectorXd q_, v_, a_, Q_;
  Eigen::VectorXd a_prev_;      // acceleration of the step before (predictor)
  double old_matrix_dt_ = 0.0;  // dt of the matrix lu_ holds from an earlier step (0: none)
  bool old_matrix_fd_ = false;  // ... and it came from finite differences
  bool have_prev_ = false;
  // Scratch (sized once).
  Eigen::VectorXd q_pred_, v_pred_, a_try_, q_try_, v_try_, R_, Q_try_, da_, R_fd_, Q_fd_, q_fd_,
      v_fd_, scale_, R_old_;
  Eigen::MatrixXd K_, C_, J_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace bt::integrators

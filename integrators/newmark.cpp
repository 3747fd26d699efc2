#include "integrators/newmark.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bt::integrators {

void check_params(const NewmarkParams& p) {
  if (!(p.beta >= 0.0 && p.beta <= 0.5)) {
    throw std::invalid_argument("Newmark beta = " + std::to_string(p.beta) +
                                " is outside [0, 0.5]");
  }
  if (!(p.gamma >= 0.5 && p.gamma <= 1.0)) {
    throw std::invalid_argument("Newmark gamma = " + std::to_string(p.gamma) +
                                " is outside [0.5, 1]");
  }
}

NewmarkIntegrator::NewmarkIntegrator(const Eigen::MatrixXd& mass, const NewmarkParams& params,
                                     const NewtonOptions& newton)
    : M_(mass), params_(params), newton_(newton) {
  check_params(params_);
  if (M_.rows() != M_.cols()) throw std::invalid_argument("Newmark: mass matrix must be square");
  const Eigen::Index n = M_.rows();
  for (Eigen::VectorXd* v :
       {&q_, &v_, &a_, &Q_, &q_pred_, &v_pred_, &a_try_, &q_try_, &v_try_, &R_, &Q_try_, &da_,
        &R_fd_, &Q_fd_, &q_fd_, &v_fd_, &scale_, &a_prev_, &R_old_}) {
    v->setZero(n);
  }
  K_.setZero(n, n);
  C_.setZero(n, n);
  J_.setZero(n, n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
}

void NewmarkIntegrator::initialize(NewmarkProblem& problem, double t0, const Eigen::VectorXd& q0,
                                   const Eigen::VectorXd& v0) {
  if (q0.size() != M_.rows() || v0.size() != M_.rows()) {
    throw std::invalid_argument("Newmark: state size does not match the mass matrix");
  }
  t_ = t0;
  q_ = q0;
  v_ = v0;
  have_prev_ = false;
  old_matrix_dt_ = 0.0;
  old_matrix_fd_ = false;
  problem.force(t_, q_, v_, Q_);
  if (M_.rows() > 0) {
    lu_.compute(M_);
    a_ = lu_.solve(Q_);
  }
}

double NewmarkIntegrator::residual(NewmarkProblem& problem, double t, double dt,
                                   NewmarkStepReport& rep) {
  // In place (the helpers in the header return new vectors).
  q_try_ = q_pred_ + (params_.beta * dt * dt) * a_try_;
  v_try_ = v_pred_ + (params_.gamma * dt) * a_try_;
  problem.force(t, q_try_, v_try_, Q_try_);
  ++rep.evaluations;
  R_.noalias() = M_ * a_try_;
  R_ -= Q_try_;
  return R_.size() > 0 ? R_.lpNorm<Eigen::Infinity>() : 0.0;
}

bool NewmarkIntegrator::residual_converged(NewmarkProblem& problem) {
  problem.force_scale(scale_);
  // The largest force in the balance, |M a|_inf and |Q|_inf (M a = R + Q), is a floor
  // of every coordinate's scale.
  const double floor =
      std::max((R_ + Q_try_).lpNorm<Eigen::Infinity>(), Q_try_.lpNorm<Eigen::Infinity>());
  for (Eigen::Index i = 0; i < R_.size(); ++i) {
    scale_[i] = std::max(scale_[i], floor);
    if (!(std::abs(R_[i]) <= newton_.residual_abs_tol + newton_.residual_rel_tol * scale_[i]))
      return false;
  }
  return true;
}

bool NewmarkIntegrator::linear_step_converged() const {
  // Force change of the correction, Q(a + da) - Q(a) = (M - J) da to first order; the
  // residual there is second order in da. scale_ is the last residual test's.
  for (Eigen::Index i = 0; i < da_.size(); ++i) {
    const double dQi = (M_.row(i) - J_.row(i)).dot(da_);
    const double bound = newton_.residual_abs_tol + newton_.residual_rel_tol * scale_[i];
    if (!(std::abs(dQi) <= newton_.linear_step_factor * bound)) return false;
    if (!(std::abs(R_[i]) <= 100.0 * bound)) return false;
  }
  return true;
}

bool NewmarkIntegrator::increment_converged(double dt, double factor) const {
  // A change da of the acceleration moves q by beta dt^2 da (v by gamma dt da, which
  // over the step moves q by about gamma dt^2 da).
  const double lever = std::max(params_.beta, params_.gamma) * dt * dt;
  for (Eigen::Index i = 0; i < da_.size(); ++i) {
    if (!(lever * std::abs(da_[i]) <=
          factor * newton_.increment_rel_tol * (1.0 + std::abs(q_try_[i]))))
      return false;
  }
  return true;
}

void NewmarkIntegrator::fd_jacobian(NewmarkProblem& problem, double t, double dt,
                                    NewmarkStepReport& rep) {
  // Columns of J = dR/da by forward differences, perturbing one acceleration at a time
  // by an amount that moves q (or v when beta = 0) by fd_rel_step relative.
  const double bq = params_.beta * dt * dt;
  const double gv = params_.gamma * dt;
  for (Eigen::Index j = 0; j < a_try_.size(); ++j) {
    const double h = bq > 0.0 ? newton_.fd_rel_step * (1.0 + std::abs(q_try_[j])) / bq
                              : newton_.fd_rel_step * (1.0 + std::abs(v_try_[j])) / gv;
    q_fd_ = q_try_;
    v_fd_ = v_try_;
    q_fd_[j] += bq * h;
    v_fd_[j] += gv * h;
    problem.force(t, q_fd_, v_fd_, Q_fd_);
    ++rep.evaluations;
    J_.col(j) = M_.col(j) - (Q_fd_ - Q_try_) / h;
  }
}

void NewmarkIntegrator::form_matrix(NewmarkProblem& problem, double t, double dt,
                                    NewmarkStepReport& rep) {
  ++rep.jacobians;
  if (problem.jacobian(K_, C_)) {
    J_ = M_ - (params_.beta * dt * dt) * K_ - (params_.gamma * dt) * C_;
    old_matrix_fd_ = false;
  } else {
    fd_jacobian(problem, t, dt, rep);
    rep.used_fd = true;
    old_matrix_fd_ = true;
  }
  lu_.compute(J_);
}

NewmarkStepReport NewmarkIntegrator::step(NewmarkProblem& problem, double dt) {
  NewmarkStepReport rep;
  const double t_new = t_ + dt;
  if (M_.rows() == 0) {
    // Every coordinate prescribed: one evaluation so the problem sees the new time.
    problem.force(t_new, q_, v_, Q_);
    rep.evaluations = 1;
    t_ = t_new;
    rep.converged = true;
    return rep;
  }
  q_pred_ = q_ + dt * v_ + (dt * dt * (0.5 - params_.beta)) * a_;
  v_pred_ = v_ + (dt * (1.0 - params_.gamma)) * a_;
  // Starting guess: the acceleration extrapolated linearly from the last two steps.
  if (have_prev_) {
    a_try_ = 2.0 * a_ - a_prev_;
  } else {
    a_try_ = a_;
  }

  double res = residual(problem, t_new, dt, rep);
  bool have_matrix = false;     // J_ and lu_ hold a matrix of this step
  bool fresh = false;           // ... formed at the current iterate
  bool last_is_iterate = true;  // the problem's last evaluation is at a_try_
  bool stale = false;           // J_ and lu_ hold the last step's matrix, used for this one
  bool stale_tried = false;
  while (true) {
    if (residual_converged(problem)) {
      rep.converged = true;
      break;
    }
    if (rep.iterations >= newton_.max_iterations) break;
    if (!have_matrix && old_matrix_dt_ == dt) {
      // Before paying for a new matrix: a correction at round-off level by the last
      // step's matrix (within half the test, for its staleness) ends the step as it is.
      da_ = lu_.solve(R_);
      da_ = -da_;
      if (da_.allFinite() && increment_converged(dt, 0.5)) {
        rep.converged = true;
        break;
      }
      // A finite-difference matrix costs n evaluations (and one more at the accepted
      // iterate): first try a correction by the last step's.
      if (newton_.reuse_jacobian && old_matrix_fd_ && !stale_tried && da_.allFinite()) {
        have_matrix = stale = stale_tried = true;
        fresh = false;
      }
    }
    if (!have_matrix) {
      form_matrix(problem, t_new, dt, rep);
      old_matrix_dt_ = dt;
      have_matrix = fresh = true;
      stale = false;
      last_is_iterate = !rep.used_fd;
    }
    da_ = lu_.solve(R_);
    da_ = -da_;
    if (!da_.allFinite()) break;
    if (increment_converged(dt, stale ? 0.5 : 1.0) && std::isfinite(res)) {
      rep.converged = true;
      break;
    }
    if (fresh && last_is_iterate && linear_step_converged()) {
      // The correction from a matrix formed at this iterate changes the force by little
      // (linear_step_converged): take it without evaluating there (the problem's last
      // evaluation stands for the accepted state).
      a_try_ += da_;
      q_try_ = q_pred_ + (params_.beta * dt * dt) * a_try_;
      v_try_ = v_pred_ + (params_.gamma * dt) * a_try_;
      rep.converged = true;
      rep.linear_accept = true;
      ++rep.iterations;
      break;
    }
    ++rep.iterations;
    // Backtracking: the tyre force has kinks (contact onset, F_z = max(., 0)) where
    // a full Newton step can overshoot; halve until the residual decreases.
    double lambda = 1.0;
    const double res_old = res;
    R_old_ = R_;
    a_try_ += da_;
    res = residual(problem, t_new, dt, rep);
    while (!(res < res_old) && lambda > 1.0 / 64.0) {
      lambda *= 0.5;
      a_try_ -= lambda * da_;
      res = residual(problem, t_new, dt, rep);
    }
    last_is_iterate = true;
    fresh = false;
    if (!newton_.reuse_jacobian || !(res < res_old) || lambda < 1.0 ||
        (stale && !(res <= 0.1 * res_old))) {
      // The full step did not reduce R (or the last step's matrix did not cut it tenfold): a
      // new matrix at the iterate.
      have_matrix = false;
    } else if (!(res <= 0.5 * res_old)) {
      // Broyden's update: the secant of this iteration corrects the reused matrix at
      // no evaluation (n is small: the refactorization is cheap).
      const double dd = (lambda * da_).squaredNorm();
      if (dd > 0.0) {
        J_ += ((R_ - R_old_) - J_ * (lambda * da_)) * (lambda * da_).transpose() / dd;
        lu_.compute(J_);
      }
    }
  }
  // Finite differences evaluated off the iterate last: evaluate at it once more so the
  // problem's last evaluation is the accepted state.
  if (!last_is_iterate) res = residual(problem, t_new, dt, rep);
  rep.residual = res;
  t_ = t_new;
  q_ = q_try_;
  v_ = v_try_;
  a_prev_ = a_;
  have_prev_ = true;
  a_ = a_try_;
  Q_ = Q_try_;
  return rep;
}

}  // namespace bt::integrators

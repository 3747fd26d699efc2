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
  for (Eigen::VectorXd* v : {&q_, &v_, &a_, &Q_, &q_pred_, &v_pred_, &a_try_, &q_try_, &v_try_, &R_,
                             &Q_try_, &da_, &R_fd_, &Q_fd_, &q_fd_, &v_fd_}) {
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
  problem.force(t_, q_, v_, Q_, nullptr, nullptr);
  if (M_.rows() > 0) {
    lu_.compute(M_);
    a_ = lu_.solve(Q_);
  }
}

double NewmarkIntegrator::residual(NewmarkProblem& problem, double t, double dt, bool want_jacobian,
                                   bool& have_jacobian) {
  // In place (the helpers in the header return new vectors).
  q_try_ = q_pred_ + (params_.beta * dt * dt) * a_try_;
  v_try_ = v_pred_ + (params_.gamma * dt) * a_try_;
  have_jacobian = problem.force(t, q_try_, v_try_, Q_try_, want_jacobian ? &K_ : nullptr,
                                want_jacobian ? &C_ : nullptr) &&
                  want_jacobian;
  R_.noalias() = M_ * a_try_;
  R_ -= Q_try_;
  return R_.size() > 0 ? R_.lpNorm<Eigen::Infinity>() : 0.0;
}

void NewmarkIntegrator::fd_jacobian(NewmarkProblem& problem, double t, double dt) {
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
    problem.force(t, q_fd_, v_fd_, Q_fd_, nullptr, nullptr);
    J_.col(j) = M_.col(j) - (Q_fd_ - Q_try_) / h;
  }
}

NewmarkStepReport NewmarkIntegrator::step(NewmarkProblem& problem, double dt) {
  NewmarkStepReport rep;
  const double t_new = t_ + dt;
  if (M_.rows() == 0) {
    // Every coordinate prescribed: one evaluation so the problem sees the new time.
    problem.force(t_new, q_, v_, Q_, nullptr, nullptr);
    t_ = t_new;
    rep.converged = true;
    return rep;
  }
  const double bq = params_.beta * dt * dt;
  const double gv = params_.gamma * dt;
  q_pred_ = q_ + dt * v_ + (dt * dt * (0.5 - params_.beta)) * a_;
  v_pred_ = v_ + (dt * (1.0 - params_.gamma)) * a_;
  // Starting guess: the acceleration extrapolated linearly from the last two steps.
  if (have_prev_) {
    a_try_ = 2.0 * a_ - a_prev_;
  } else {
    a_try_ = a_;
  }

  bool have_jac = false;
  double res = residual(problem, t_new, dt, true, have_jac);
  auto tolerance = [&]() {
    // M a = R + Q: no temporary vector.
    const double scale =
        std::max((R_ + Q_try_).lpNorm<Eigen::Infinity>(), Q_try_.lpNorm<Eigen::Infinity>());
    return newton_.residual_abs_tol + newton_.residual_rel_tol * scale;
  };
  while (true) {
    if (res <= tolerance()) {
      rep.converged = true;
      break;
    }
    if (rep.iterations >= newton_.max_iterations) break;
    if (have_jac) {
      J_ = M_ - bq * K_ - gv * C_;
    } else {
      fd_jacobian(problem, t_new, dt);
      rep.used_fd = true;
    }
    lu_.compute(J_);
    da_ = lu_.solve(R_);
    da_ = -da_;
    if (!da_.allFinite()) break;
    ++rep.iterations;
    // Backtracking: the tyre force has kinks (contact onset, F_z = max(., 0)) where
    // a full Newton step can overshoot; halve until the residual decreases.
    double lambda = 1.0;
    const double res_old = res;
    a_try_ += da_;
    res = residual(problem, t_new, dt, true, have_jac);
    while (!(res < res_old) && lambda > 1.0 / 64.0) {
      lambda *= 0.5;
      a_try_ -= lambda * da_;
      res = residual(problem, t_new, dt, true, have_jac);
    }
    // An update at round-off level of the state: nothing more to gain.
    bool tiny = true;
    for (Eigen::Index i = 0; i < da_.size(); ++i) {
      const double dq = std::max(bq, gv * dt) * std::abs(lambda * da_[i]);
      tiny = tiny && dq <= newton_.increment_rel_tol * (1.0 + std::abs(q_try_[i]));
    }
    if (tiny && std::isfinite(res)) {
      rep.converged = true;
      break;
    }
  }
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

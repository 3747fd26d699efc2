// Newmark's method against closed forms: energy conservation of the average-
// acceleration rule, the numerical damping its amplification matrix predicts, second
// order of accuracy, exact free fall, and Newton with finite-difference Jacobians.
#include "integrators/newmark.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace bt::integrators {
namespace {

// m q'' + c q' + k q = f0 (one coordinate), optionally without Jacobian.
class LinearOscillator : public NewmarkProblem {
 public:
  LinearOscillator(double k, double c, double f0, bool jacobian)
      : k_(k), c_(c), f0_(f0), jacobian_(jacobian) {}
  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             Eigen::VectorXd& Q) override {
    Q.resize(1);
    Q[0] = f0_ - k_ * q[0] - c_ * v[0];
    ++calls;
  }
  bool jacobian(Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dv) override {
    if (!jacobian_) return false;
    dQ_dq(0, 0) = -k_;
    dQ_dv(0, 0) = -c_;
    return true;
  }
  long calls = 0;

 private:
  double k_, c_, f0_;
  bool jacobian_;
};

Eigen::VectorXd vec1(double x) {
  return Eigen::VectorXd::Constant(1, x);
}

TEST(Newmark, AverageAccelerationConservesEnergyOver100kSteps) {
  const double m = 2.0, k = 2.0 * 4.0 * M_PI * M_PI;  // 1 Hz
  LinearOscillator osc(k, 0.0, 0.0, true);
  NewmarkIntegrator nm(Eigen::MatrixXd::Constant(1, 1, m), {0.25, 0.5});
  nm.initialize(osc, 0.0, vec1(0.1), vec1(0.3));
  auto energy = [&]() { return 0.5 * m * nm.v()[0] * nm.v()[0] + 0.5 * k * nm.q()[0] * nm.q()[0]; };
  const double e0 = energy();
  double worst = 0.0;
  for (int n = 0; n < 100000; ++n) {
    const NewmarkStepReport r = nm.step(osc, 0.01);
    ASSERT_TRUE(r.converged) << "step " << n;
    worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(nm.t(), 1000.0, 1e-6);
}

// The amplification matrix of Newmark for q'' = -w^2 q with state (q, v), written from
// the update formulas: (1 + b W^2) q1 = (1 - (1/2 - b) W^2) q0 + h v0 and
// v1 = v0 - h w^2 ((1 - g) q0 + g q1), W = w h.
Eigen::Matrix2d amplification(double w, double h, double b, double g) {
  const double W2 = w * w * h * h;
  const double d = 1.0 + b * W2;
  Eigen::Matrix2d A;
  A(0, 0) = (1.0 - (0.5 - b) * W2) / d;
  A(0, 1) = h / d;
  A(1, 0) = -h * w * w * ((1.0 - g) + g * A(0, 0));
  A(1, 1) = 1.0 - h * w * w * g * A(0, 1);
  return A;
}

TEST(Newmark, NumericalDampingMatchesSpectralRadius) {
  const double w = 2.0 * M_PI, h = 0.05;
  // gamma = 1/2 (beta = 1/4): spectral radius 1, the method itself adds no damping.
  for (double g : {0.5, 0.55, 0.6, 0.7}) {
    const double b = 0.25 * (g + 0.5) * (g + 0.5);
    LinearOscillator osc(w * w, 0.0, 0.0, true);
    NewmarkIntegrator nm(Eigen::MatrixXd::Identity(1, 1), {b, g});
    nm.initialize(osc, 0.0, vec1(1.0), vec1(0.0));
    const Eigen::EigenSolver<Eigen::Matrix2d> es(amplification(w, h, b, g));
    const double rho = std::abs(es.eigenvalues()[0]);
    ASSERT_NEAR(rho, std::abs(es.eigenvalues()[1]), 1e-12);  // complex pair: oscillatory
    ASSERT_LE(rho, 1.0 + 1e-14);
    if (g > 0.5) {
      ASSERT_LT(rho, 1.0 - 1e-3);
    }
    const Eigen::Matrix2cd Vinv = es.eigenvectors().inverse();
    auto modal = [&]() {
      const Eigen::Vector2cd z = Vinv * Eigen::Vector2cd(nm.q()[0], nm.v()[0]);
      return std::abs(z[0]);
    };
    const double z0 = modal();
    const int steps = 200;
    for (int n = 0; n < steps; ++n) ASSERT_TRUE(nm.step(osc, h).converged);
    const double measured = std::log(modal() / z0) / steps;
    EXPECT_NEAR(measured, std::log(rho), 1e-9 * std::abs(std::log(rho)) + 1e-12) << "gamma " << g;
  }
}

// Damped oscillator q'' + 2 z w q' + w^2 q = 0 with its closed-form solution.
double damped_error(double h, bool jacobian) {
  const double w = 3.0, z = 0.1, q0 = 0.2, v0 = -0.5, T = 2.0;
  LinearOscillator osc(w * w, 2.0 * z * w, 0.0, jacobian);
  NewmarkIntegrator nm(Eigen::MatrixXd::Identity(1, 1), {0.25, 0.5});
  nm.initialize(osc, 0.0, vec1(q0), vec1(v0));
  const int steps = static_cast<int>(std::lround(T / h));
  for (int n = 0; n < steps; ++n) nm.step(osc, h);
  const double wd = w * std::sqrt(1.0 - z * z);
  const double B = (v0 + z * w * q0) / wd;
  const double exact = std::exp(-z * w * T) * (q0 * std::cos(wd * T) + B * std::sin(wd * T));
  return std::abs(nm.q()[0] - exact);
}

TEST(Newmark, SecondOrderGlobalError) {
  for (bool jac : {true, false}) {
    const double e1 = damped_error(0.02, jac), e2 = damped_error(0.01, jac),
                 e3 = damped_error(0.005, jac);
    EXPECT_NEAR(e1 / e2, 4.0, 0.2) << "jacobian " << jac;
    EXPECT_NEAR(e2 / e3, 4.0, 0.2) << "jacobian " << jac;
  }
}

TEST(Newmark, FreeFallIsExact) {
  const double g0 = 9.81, m = 3.0;
  for (auto p : {NewmarkParams{0.25, 0.5}, NewmarkParams{0.3025, 0.6}, NewmarkParams{0.0, 0.5}}) {
    LinearOscillator fall(0.0, 0.0, -m * g0, true);
    NewmarkIntegrator nm(Eigen::MatrixXd::Constant(1, 1, m), p);
    nm.initialize(fall, 0.0, vec1(0.35), vec1(1.2));
    for (int n = 0; n < 1000; ++n) nm.step(fall, 1e-3);
    const double t = nm.t();
    EXPECT_NEAR(nm.q()[0], 0.35 + 1.2 * t - 0.5 * g0 * t * t, 1e-12);
    EXPECT_NEAR(nm.v()[0], 1.2 - g0 * t, 1e-12);
    EXPECT_NEAR(nm.a()[0], -g0, 1e-12);
  }
}

// Two coupled nonlinear coordinates (a Duffing pair) without Jacobian: Newton on
// finite differences must converge every step, and refinement must show order 2.
class Duffing2 : public NewmarkProblem {
 public:
  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             Eigen::VectorXd& Q) override {
    Q.resize(2);
    Q[0] = -4.0 * q[0] - 10.0 * q[0] * q[0] * q[0] + 1.0 * (q[1] - q[0]) - 0.2 * v[0];
    Q[1] = -1.0 * (q[1] - q[0]) - 3.0 * q[1] * std::abs(q[1]);
  }
};

Eigen::Vector2d duffing_end(double h, int* max_iter) {
  Duffing2 d;
  Eigen::MatrixXd M(2, 2);
  M << 1.0, 0.0, 0.0, 0.5;
  NewmarkIntegrator nm(M, {0.25, 0.5});
  nm.initialize(d, 0.0, Eigen::Vector2d(0.5, -0.2), Eigen::Vector2d(0.0, 1.0));
  const int steps = static_cast<int>(std::lround(1.0 / h));
  for (int n = 0; n < steps; ++n) {
    const NewmarkStepReport r = nm.step(d, h);
    EXPECT_TRUE(r.converged);
    // A matrix is formed only when the predictor fails the residual test.
    if (r.jacobians > 0) {
      EXPECT_TRUE(r.used_fd);
    }
    EXPECT_LE(r.jacobians, 1);
    *max_iter = std::max(*max_iter, r.iterations);
  }
  return nm.q();
}

TEST(Newmark, NonlinearWithFiniteDifferenceJacobianConvergesAtSecondOrder) {
  int it = 0;
  const Eigen::Vector2d ref = duffing_end(1.0 / 6400.0, &it);
  const double e1 = (duffing_end(1.0 / 100.0, &it) - ref).norm();
  const double e2 = (duffing_end(1.0 / 200.0, &it) - ref).norm();
  EXPECT_NEAR(e1 / e2, 4.0, 0.3);
  EXPECT_LE(it, 8);
}

// The Duffing pair on finite differences, counting evaluations and remembering the
// state of the last one (the state a problem with history would commit).
class CountedDuffing2 : public Duffing2 {
 public:
  void force(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             Eigen::VectorXd& Q) override {
    Duffing2::force(t, q, v, Q);
    last_q = q;
    ++calls;
  }
  Eigen::VectorXd last_q;
  long calls = 0;
};

// A finite-difference matrix costs n evaluations plus one at the accepted iterate, so
// Newton corrects first with the last step's matrix: over 1000 steps of 1 ms the pair
// takes about two evaluations per step (predictor and one correction; a new matrix
// every step would cost four, at most ten steps form one), the accepted state satisfies M a = Q
// within the residual test and is the state evaluated last, and the motion is that of full Newton.
TEST(Newmark, FiniteDifferenceMatrixIsReusedAcrossSteps) {
  Eigen::MatrixXd M(2, 2);
  M << 1.0, 0.0, 0.0, 0.5;
  auto run = [&](bool reuse, double* evaluations_per_step) {
    NewtonOptions opt;
    opt.reuse_jacobian = reuse;
    CountedDuffing2 d;
    NewmarkIntegrator nm(M, {0.25, 0.5}, opt);
    nm.initialize(d, 0.0, Eigen::Vector2d(0.5, -0.2), Eigen::Vector2d(0.0, 1.0));
    const long calls0 = d.calls;
    long fd_steps = 0;
    for (int n = 0; n < 1000; ++n) {
      const NewmarkStepReport r = nm.step(d, 1e-3);
      EXPECT_TRUE(r.converged) << n;
      if (r.used_fd) ++fd_steps;
      EXPECT_EQ(d.last_q, nm.q()) << n;
      Eigen::VectorXd Q(2);
      d.Duffing2::force(nm.t(), nm.q(), nm.v(), Q);
      EXPECT_LE((M * nm.a() - Q).lpNorm<Eigen::Infinity>(), 1e-8) << n;
    }
    *evaluations_per_step = static_cast<double>(d.calls - calls0) / 1000.0;
    if (reuse) {
      EXPECT_LT(fd_steps, 10);
    }
    return Eigen::Vector2d(nm.q());
  };
  double reused = 0.0, full = 0.0;
  const Eigen::Vector2d q_reused = run(true, &reused);
  const Eigen::Vector2d q_full = run(false, &full);
  EXPECT_LE(reused, 2.01);  // the first step forms the matrix
  EXPECT_GT(full, reused);
  EXPECT_LE((q_reused - q_full).lpNorm<Eigen::Infinity>(), 1e-9);
}

// A hardening Duffing oscillator q'' = -k q - c q^3 with its exact Jacobian, on steps
// large enough that Newton needs several iterations.
class Duffing1 : public NewmarkProblem {
 public:
  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd&,
             Eigen::VectorXd& Q) override {
    Q.resize(1);
    Q[0] = -k * q[0] - c * q[0] * q[0] * q[0];
    last_q = q[0];
    ++calls;
  }
  bool jacobian(Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dv) override {
    dQ_dq(0, 0) = -k - 3.0 * c * last_q * last_q;
    dQ_dv(0, 0) = 0.0;
    ++jacobians;
    return true;
  }
  double k = 1.0, c = 400.0, last_q = 0.0;
  long calls = 0, jacobians = 0;
};

// The matrix of a step's first iterate, reused with Broyden's update, converges
// superlinearly: to |R| <= 1e-11 N within 6 iterations and one matrix per step; full
// Newton (a matrix per iteration) quadratically, within 5; both give the same motion.
TEST(Newmark, ReusedJacobianConvergesSuperlinearlyOnANonlinearOscillator) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(1, 1);
  auto run = [&](bool reuse, int max_iter, int max_jac) {
    NewtonOptions opt;
    opt.reuse_jacobian = reuse;
    opt.residual_rel_tol = 0.0;
    opt.residual_abs_tol = 1e-11;
    opt.increment_rel_tol = 0.0;
    Duffing1 d;
    NewmarkIntegrator nm(M, {0.25, 0.5}, opt);
    nm.initialize(d, 0.0, vec1(0.5), vec1(0.0));
    for (int n = 0; n < 200; ++n) {
      const long jac0 = d.jacobians;
      const NewmarkStepReport r = nm.step(d, 0.02);
      EXPECT_TRUE(r.converged) << n;
      EXPECT_LE(r.iterations, max_iter) << n;
      EXPECT_LE(d.jacobians - jac0, max_jac) << n;
      EXPECT_EQ(r.jacobians, d.jacobians - jac0);
      // The accepted state satisfies M a = Q: evaluated there, or (linear step) within
      // the tolerance of the evaluation it stands for plus a second-order residual.
      Eigen::VectorXd Q(1);
      d.force(0.0, nm.q(), nm.v(), Q);
      EXPECT_LE(std::abs(nm.a()[0] - Q[0]), 1e-9) << n;
    }
    return nm.q()[0];
  };
  const double q_reuse = run(true, 6, 1);
  const double q_full = run(false, 5, 5);
  EXPECT_NEAR(q_reuse, q_full, 1e-9);
}

// A linear problem: the first correction of a fresh matrix is exact, so a step takes at
// most two evaluations (predictor, corrected state) and one matrix.
TEST(Newmark, LinearProblemTakesOneCorrectionPerStep) {
  LinearOscillator osc(1e4, 3.0, 2.0, true);
  Eigen::MatrixXd M = Eigen::MatrixXd::Constant(1, 1, 2.0);
  NewmarkIntegrator nm(M, {0.25, 0.5});
  nm.initialize(osc, 0.0, vec1(0.01), vec1(0.0));
  for (int n = 0; n < 100; ++n) {
    const long before = osc.calls;
    const NewmarkStepReport r = nm.step(osc, 1e-3);
    ASSERT_TRUE(r.converged);
    EXPECT_LE(osc.calls - before, 2) << n;
    EXPECT_EQ(r.evaluations, osc.calls - before);
    EXPECT_LE(r.jacobians, 1);
    EXPECT_LE(r.iterations, 1);
  }
}

TEST(Newmark, RejectsParametersOutsideTheirRanges) {
  EXPECT_THROW(check_params({-0.1, 0.5}), std::invalid_argument);
  EXPECT_THROW(check_params({0.6, 0.5}), std::invalid_argument);
  EXPECT_THROW(check_params({0.25, 0.4}), std::invalid_argument);
  EXPECT_THROW(check_params({0.25, 1.1}), std::invalid_argument);
  EXPECT_NO_THROW(check_params({0.25, 0.5}));
}

// A rig with every coordinate prescribed: no unknowns, but the problem must still be
// evaluated once at the new time (the tyre outputs depend on it).
class Empty : public NewmarkProblem {
 public:
  void force(double t, const Eigen::VectorXd& q, const Eigen::VectorXd&,
             Eigen::VectorXd& Q) override {
    EXPECT_EQ(q.size(), 0);
    Q.resize(0);
    last_t = t;
    ++calls;
  }
  long calls = 0;
  double last_t = -1.0;
};

TEST(Newmark, NoFreeCoordinatesStillEvaluatesAtTheNewTime) {
  Empty none;
  NewmarkIntegrator nm(Eigen::MatrixXd(0, 0), {0.25, 0.5});
  nm.initialize(none, 0.0, Eigen::VectorXd(0), Eigen::VectorXd(0));
  const long before = none.calls;
  EXPECT_TRUE(nm.step(none, 0.1).converged);
  EXPECT_EQ(none.calls, before + 1);
  EXPECT_NEAR(none.last_t, 0.1, 1e-15);
  EXPECT_NEAR(nm.t(), 0.1, 1e-15);
}

}  // namespace
}  // namespace bt::integrators

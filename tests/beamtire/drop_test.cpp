// The thesis drop (§3.3.1) on a small vertical Newmark rig built from
// integrators/newmark.h: energy with average acceleration, settling with damping.
#include <gtest/gtest.h>

#include <cmath>

#include "beamtire/beam_tyre.h"
#include "integrators/newmark.h"

namespace bt::beamtire {
namespace {

constexpr double kG = 9.81;

// Free vertical hub of mass m under gravity on the beam tyre.
class VerticalRig final : public integrators::NewmarkProblem {
 public:
  VerticalRig(BeamTyre& t, const contact::Ground& g, double m, double dt)
      : tyre(t), ground(g), mass(m), dt_s(dt) {}
  RimPose pose(double z) const {
    RimPose p;
    p.p_W = Eigen::Vector3d(0.0, 0.0, z);
    return p;
  }
  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd&,
             Eigen::VectorXd& Q) override {
    const BeamResult& r = tyre.evaluate(pose(q[0]), ground, dt_s);
    ++evaluations;
    Q[0] = r.F_W.z() - mass * kG;
  }
  bool jacobian(Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dv) override {
    BeamJacobian jac;
    tyre.jacobian(jac);
    dQ_dq(0, 0) = jac.dQ_dq(2, 2);
    dQ_dv(0, 0) = 0.0;
    return true;
  }
  // Elastic energy of the net, 1/2 u^T A u = 1/2 sum over contact of f u.
  double elastic_energy() const {
    double U = 0.0;
    for (int e : tyre.contact_elements()) U += 0.5 * tyre.force_N(Dir::r, e) * tyre.u_m(Dir::r, e);
    return U;
  }
  BeamTyre& tyre;
  const contact::Ground& ground;
  double mass, dt_s;
  long evaluations = 0;
};

struct DropRun {
  double peak_Fz = 0.0, first_contact_t = -1.0, second_contact_t = -1.0;
  double max_energy_drift = 0.0, final_z = 0.0, final_v = 0.0;
  double evals_per_step = 0.0;
};

DropRun drop(const BeamTyreParams& p, double mass, double dt, double t_end,
             integrators::NewmarkParams nm) {
  BeamTyre tyre(p);
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  VerticalRig rig(tyre, level, mass, dt);
  integrators::NewmarkIntegrator integ(Eigen::MatrixXd::Identity(1, 1) * mass, nm);
  Eigen::VectorXd q0(1), v0(1);
  q0 << 0.35;
  v0 << 0.0;
  integ.initialize(rig, 0.0, q0, v0);
  tyre.commit(rig.pose(0.35), level, dt);
  DropRun out;
  const double E0 = mass * kG * 0.35;
  bool in_contact = false;
  const long steps = std::lround(t_end / dt);
  rig.evaluations = 0;
  for (long s = 1; s <= steps; ++s) {
    const auto rep = integ.step(rig, dt);
    EXPECT_TRUE(rep.converged);
    tyre.commit(rig.pose(integ.q()[0]), level, dt);
    const BeamResult& r = tyre.result();
    const double t = integ.t();
    out.peak_Fz = std::max(out.peak_Fz, r.F_W.z());
    const bool c = r.patch.n_contact > 0;
    if (c && !in_contact) {
      if (out.first_contact_t < 0)
        out.first_contact_t = t;
      else if (out.second_contact_t < 0)
        out.second_contact_t = t;
    }
    in_contact = c;
    const double v = integ.v()[0];
    const double E = 0.5 * mass * v * v + mass * kG * integ.q()[0] + rig.elastic_energy();
    out.max_energy_drift = std::max(out.max_energy_drift, std::abs(E - E0) / E0);
  }
  out.final_z = integ.q()[0];
  out.final_v = integ.v()[0];
  out.evals_per_step = static_cast<double>(rig.evaluations) / static_cast<double>(steps);
  return out;
}

BeamTyreParams thesis_drop() {
  BeamTyreParams p;
  p.n_circ = 60;
  p.n_lat = 4;
  return p;
}

TEST(Drop, AverageAccelerationConservesEnergyUpToContactSwitching) {
  const DropRun a = drop(thesis_drop(), 20.0, 1e-3, 1.0, {0.25, 0.5});
  const DropRun b = drop(thesis_drop(), 20.0, 0.5e-3, 1.0, {0.25, 0.5});
  // It keeps bouncing: a second impact happens.
  EXPECT_GT(a.second_contact_t, a.first_contact_t);
  EXPECT_LT(a.max_energy_drift, 0.02);
  // The error is the contact-switching (non-smooth force) cost: it shrinks with dt.
  EXPECT_LT(b.max_energy_drift, 0.75 * a.max_energy_drift);
  // Free fall 0.045 m before the first contact: t = sqrt(2 h / g).
  EXPECT_NEAR(a.first_contact_t, std::sqrt(2 * 0.045 / kG), 1.5e-3);
  EXPECT_LT(a.evals_per_step, 4.0);
}

TEST(Drop, NumericalDampingWithGammaAboveHalfLosesEnergy) {
  const DropRun a = drop(thesis_drop(), 20.0, 1e-3, 1.0, {0.25, 0.5});
  const DropRun c = drop(thesis_drop(), 20.0, 1e-3, 1.0, {0.3025, 0.6});
  EXPECT_LT(c.peak_Fz, a.peak_Fz * 1.001);
  EXPECT_GT(c.max_energy_drift, a.max_energy_drift);
}

// Static deflection under m g found by bisection on static evaluations.
double static_height(const BeamTyreParams& p, double weight) {
  BeamTyre tyre(p);
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  double lo = p.r_ref_m - 0.1, hi = p.r_ref_m;
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    RimPose pose;
    pose.p_W = Eigen::Vector3d(0, 0, mid);
    (tyre.evaluate(pose, level, 0.0).F_W.z() > weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Drop, DampedDropSettlesAtStaticDeflection) {
  BeamTyreParams p = thesis_drop();
  p.damping_r_Nspm = 60.0;
  const DropRun d = drop(p, 20.0, 1e-3, 3.0, {0.25, 0.5});
  const double h = static_height(p, 20.0 * kG);
  EXPECT_NEAR(d.final_z, h, 2e-5);
  EXPECT_LT(std::abs(d.final_v), 1e-3);
}

}  // namespace
}  // namespace bt::beamtire

// The soil stages on several threads: on a net above the parallel threshold the coloured
// sweep over soil nodes reaches the compliant ground's equilibrium (checked row by row
// against the force law), and a tyre rolling on soil gives bit-identical wrenches,
// Jacobians, element states and soil surfaces on 1, 2 and 4 threads, with one parallel
// region per evaluation and the soil's stages in it counted at every evaluation (the test
// fails if they stay serial), and the same inside an outer team without any region.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "beamtire/friction_kinematic.h"
#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"
#include "contact/ground.h"
#include "terrain/soil_grid.h"
#include "terrain/soil_presets.h"

namespace bt::beamtire {
namespace {

using parallel::Region;

// Of the evaluations of a run, at least this share must enter each soil region with a
// team of two or more (as the rigid-ground parallel tests: the sanitizer build's OpenMP
// runtime was seen to give one evaluation in six a team of one, results still identical).
constexpr double kParallelShare = 5.0 / 6.0;
// The soil stages that run over a team: the ray batch with the spans it queues, the
// spans' weights, the radial solve (its coloured sweeps and reactions), the element states
// after it, the soil Jacobian and the column updates of commit.
constexpr int kSoilKinds = 6;
constexpr Region kSoilRegions[kSoilKinds] = {Region::soil,          Region::soil_prepare,
                                             Region::soil_solve,    Region::soil_state,
                                             Region::soil_jacobian, Region::soil_commit};
constexpr const char* kSoilRegionNames[kSoilKinds] = {
    "rays and spans", "span weights", "radial solve", "element states", "Jacobian", "commit"};

// A compliant ground pushing back on each node: g(u) = k_s (u - b_e) beyond b_e, a
// Winkler foundation with a curved bound (the soil's reaction has the same form: zero,
// then increasing). Stateless, so calls from several threads are safe.
class WinklerGround final : public NodeReaction {
 public:
  WinklerGround(double k_s, const std::vector<double>& bound) : k_s_(k_s), bound_(bound) {}
  double reaction(int e, double u_m, double& dg_du) const override {
    const double d = u_m - bound_[static_cast<std::size_t>(e)];
    dg_du = d > 0.0 ? k_s_ : 0.0;
    return d > 0.0 ? k_s_ * d : 0.0;
  }

 private:
  double k_s_;
  const std::vector<double>& bound_;
};

TEST(SoilParallel, ColouredSweepOverSoilNodesReachesTheCompliantEquilibrium) {
  const DirectionStiffness s{400.0, 250.0, 1000.0};
  const int nc = 1440, nl = 12, n = nc * nl;
  ASSERT_GE(n, TreadNet::kColouredMinElements);
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> seeds{300};
  w.build(seeds, 120);
  std::vector<double> bound(static_cast<std::size_t>(n), 0.0);
  std::vector<NodeType> type(static_cast<std::size_t>(n), NodeType::free);
  std::vector<double> rhs(static_cast<std::size_t>(n), 0.0), value(bound.size(), 0.0);
  for (int i = 300 - 50; i <= 300 + 50; ++i)
    for (int j = 0; j < nl; ++j) {
      const auto e = static_cast<std::size_t>(i * nl + j);
      type[e] = NodeType::soil;
      // A wheel's profile: the ground's bound deepens toward the patch centre.
      bound[e] = 0.03 * std::pow((i - 300) / 50.0, 2) - 0.01 - 0.001 * j;
      rhs[e] = 20.0;  // pressed outward against the ground
    }
  const WinklerGround ground(5000.0, bound);
  std::vector<std::vector<double>> u_runs, f_runs;
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    omp_set_num_threads(threads);
    TreadNet net(nc, nl);
    net.set_parallel_min_elements(16384);
    std::vector<std::uint8_t> active(static_cast<std::size_t>(n), 0);
    std::vector<double> u(static_cast<std::size_t>(n), 0.0), f(u.size(), 0.0);
    const NodeSpec spec{type.data(), value.data(), rhs.data(), active.data(), &ground};
    const long r0 = parallel::regions_entered(Region::soil_solve);
    const SolveStats st = net.solve(s, w, spec, u.data(), f.data(), 1e-14, 100000);
    ASSERT_TRUE(st.converged);
    if (threads > 1) {
      EXPECT_GE(parallel::regions_entered(Region::soil_solve) - r0, 1);
    }
    // Every row: (A u)_e = rhs_e + f_e with f_e = -g_e(u_e) at soil nodes, 0 at free ones.
    double worst = 0.0;
    int pressed = 0;
    auto at = [&](int i, int j) { return u[static_cast<std::size_t>(((i + nc) % nc) * nl + j)]; };
    for (int i = 300 - 170; i <= 300 + 170; ++i)
      for (int j = 0; j < nl; ++j) {
        const auto e = static_cast<std::size_t>(i * nl + j);
        double Au = (s.k_0 + 2.0 * s.k_c) * at(i, j) - s.k_c * (at(i - 1, j) + at(i + 1, j));
        for (int dj : {-1, 1})
          if (j + dj >= 0 && j + dj < nl) Au += s.k_l * (at(i, j) - at(i, j + dj));
        double dg = 0.0;
        const double g =
            type[e] == NodeType::soil ? ground.reaction(static_cast<int>(e), u[e], dg) : 0.0;
        if (type[e] == NodeType::soil) {
          EXPECT_DOUBLE_EQ(f[e], -g);
        }
        pressed += g > 0.0;
        worst = std::max(worst, std::abs(Au - rhs[e] + g));
      }
    EXPECT_LT(worst, 1e-8);
    EXPECT_GT(pressed, 100);  // the ground carries part of the patch, not all of it
    EXPECT_LT(pressed, 101 * nl);
    u_runs.push_back(u);
    f_runs.push_back(f);
  }
  EXPECT_TRUE(u_runs[0] == u_runs[1] && u_runs[0] == u_runs[2]);
  EXPECT_TRUE(f_runs[0] == f_runs[1] && f_runs[0] == f_runs[2]);
  omp_set_num_threads(1);
}

// The soil pull's tyre (examples/soil_pull.toml: distributed thesis stiffnesses, a real
// tread's shear stiffness) at 1440 x 12 = 17,280 elements on chrono_default soil.
BeamTyreParams soil_tyre() {
  BeamTyreParams ref;
  ref.n_circ = 360;
  ref.n_lat = 3;
  ref.r_ref_m = 0.305;
  ref.r_rim_m = 0.2;
  ref.width_m = 0.2;
  DistributedStiffness d = to_distributed(ref.k, ref);
  d.K_r_lateral_Npm3 = 2.8e7;
  BeamTyreParams p = ref;
  p.n_circ = 1440;
  p.n_lat = 12;
  p.k = to_element(d, p);
  return p;
}

struct SoilTrace {
  std::vector<double> wrench;  // F_W, M_W, dQ/dq, dQ/dv per evaluation
  std::vector<double> state;   // u, net forces and soil state of every element at the end
  std::string surface;         // the soil's final surface
  long evaluations = 0, steps = 0;
  int contact = 0;  // contact elements at the last step
  // Regions of each soil kind (kSoilRegions) entered with a team of >= 2.
  long regions[kSoilKinds] = {};
  // OpenMP regions the tyre forked per evaluation (least and most) and in all.
  long forks_min = 1L << 62, forks_max = 0, forks = 0;
};

// Eight steps of the tyre sinking into the soil while towed and spinning, each a trial
// evaluation at a deeper pose (as Newton's) and the accepted one with its Jacobian.
// threads = 0: as many as the caller has (inside an outer team: one).
SoilTrace roll_on_soil(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
  const BeamTyreParams p = soil_tyre();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  terrain::SoilGrid soil(sp, 0.0);
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  BeamTyre tyre(p);
  tyre.set_soil(&soil);
  FrictionParams fp;
  KinematicLaw law(fp, p, false);
  tyre.set_tangential_law(&law);
  SoilTrace tr;
  const double dt = 1e-3;
  long r0[kSoilKinds];
  for (int k = 0; k < kSoilKinds; ++k) r0[k] = parallel::regions_entered(kSoilRegions[k]);
  const long forks0 = parallel::regions_forked();
  // Forks of one evaluation (regions_forked counts every tyre's: meaningful alone).
  auto evaluate = [&](const RimPose& at, BeamJacobian* jac) -> const BeamResult& {
    const long f0 = parallel::regions_forked();
    const BeamResult& r = tyre.evaluate(at, ground, dt, jac);
    const long f = parallel::regions_forked() - f0;
    tr.forks_min = std::min(tr.forks_min, f);
    tr.forks_max = std::max(tr.forks_max, f);
    return r;
  };
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, p.r_ref_m - 0.012);
  pose.v_W = Eigen::Vector3d(0.5, 0.0, -0.05);
  pose.omega_radps = 0.45 / (p.r_ref_m - 0.012);
  for (int step = 0; step < 8; ++step) {
    pose.p_W += pose.v_W * dt;
    pose.phi_rad += pose.omega_radps * dt;
    RimPose trial = pose;
    trial.p_W.z() -= 0.002;
    evaluate(trial, nullptr);
    BeamJacobian jac;
    const BeamResult& r = evaluate(pose, &jac);
    for (int k = 0; k < 3; ++k) tr.wrench.push_back(r.F_W[k]);
    for (int k = 0; k < 3; ++k) tr.wrench.push_back(r.M_W[k]);
    for (int k = 0; k < 16; ++k) {
      tr.wrench.push_back(jac.dQ_dq(k / 4, k % 4));
      tr.wrench.push_back(jac.dQ_dv(k / 4, k % 4));
    }
    tyre.commit(pose, ground, dt);
    tr.evaluations += 2;
    ++tr.steps;
    tr.contact = r.patch.n_contact;
  }
  for (int k = 0; k < kSoilKinds; ++k)
    tr.regions[k] = parallel::regions_entered(kSoilRegions[k]) - r0[k];
  tr.forks = parallel::regions_forked() - forks0;
  for (int e = 0; e < tyre.size(); ++e) {
    for (Dir d : {Dir::theta, Dir::z, Dir::r}) {
      tr.state.push_back(tyre.u_m(d, e));
      tr.state.push_back(tyre.net_force_N(d, e));
    }
    const SoilContact::ElementState& st = tyre.soil_state(e);
    tr.state.push_back(st.normal_N);
    tr.state.push_back(st.shear_limit_N);
  }
  tr.surface = soil.esri_ascii(0);
  return tr;
}

TEST(SoilParallel, RollingOnSoilIsBitIdenticalOnOneTwoAndFourThreads) {
  const SoilTrace one = roll_on_soil(1);
  EXPECT_FALSE(one.surface.empty());
  EXPECT_GT(one.wrench[2], 200.0);  // F_z: the tyre bears on the soil
  // Over one block of contact elements (BeamTyre: 512), so the element states fork.
  EXPECT_GT(one.contact, 512);
  for (int threads : {2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const SoilTrace many = roll_on_soil(threads);
    // Every evaluation enters one parallel region, which runs its soil rays and spans, the
    // spans' weights, the radial solve and the element states over its team; every step's
    // Jacobian (one per step) runs its patch system and every commit its column updates
    // over a team.
    EXPECT_EQ(many.forks_min, 1) << "a soil evaluation ran without its parallel region";
    EXPECT_EQ(many.forks_max, 1) << "a soil evaluation forked more than one parallel region";
    for (int k = 0; k < kSoilKinds; ++k) {
      const bool per_step =
          kSoilRegions[k] == Region::soil_jacobian || kSoilRegions[k] == Region::soil_commit;
      const long runs = per_step ? many.steps : many.evaluations;
      EXPECT_GE(static_cast<double>(many.regions[k]), kParallelShare * static_cast<double>(runs))
          << "the parallel soil stage " << kSoilRegionNames[k] << " did not run";
    }
    EXPECT_TRUE(one.wrench == many.wrench) << "wrench or Jacobian differ from 1 thread";
    EXPECT_TRUE(one.state == many.state) << "element state differs from 1 thread";
    EXPECT_TRUE(one.surface == many.surface) << "soil surface differs from 1 thread";
  }
  omp_set_num_threads(1);
}

// Two tyres rolling on soil at once from inside an outer team (a vehicle's loop over its
// wheels): each runs its stages' blocks serially in the same order, entering no parallel
// region of its own, and gives the results of the same tyre alone on one thread.
TEST(SoilParallel, RollingOnSoilInsideAnOuterTeamOpensNoRegionAndMatchesOneThread) {
  const SoilTrace one = roll_on_soil(1);
  omp_set_num_threads(2);
  SoilTrace nested[2];
  long regions0[static_cast<int>(Region::count)];
  for (int k = 0; k < static_cast<int>(Region::count); ++k)
    regions0[k] = parallel::regions_entered(static_cast<Region>(k));
  const long forks0 = parallel::regions_forked();
  int outer_threads = 0;
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int w = 0; w < 2; ++w) {
    if (w == 0) outer_threads = omp_get_num_threads();
    nested[w] = roll_on_soil(0);
  }
  ASSERT_EQ(outer_threads, 2);
  EXPECT_EQ(parallel::regions_forked() - forks0, 0) << "a tyre forked inside the outer team";
  for (int k = 0; k < static_cast<int>(Region::count); ++k)
    EXPECT_EQ(parallel::regions_entered(static_cast<Region>(k)) - regions0[k], 0) << "region " << k;
  for (const SoilTrace& n : nested) {
    EXPECT_EQ(n.evaluations, one.evaluations);
    EXPECT_TRUE(one.wrench == n.wrench) << "wrench or Jacobian differ from 1 thread";
    EXPECT_TRUE(one.state == n.state) << "element state differs from 1 thread";
    EXPECT_TRUE(one.surface == n.surface) << "soil surface differs from 1 thread";
  }
  omp_set_num_threads(1);
}

}  // namespace
}  // namespace bt::beamtire

namespace bt::beamtire {
namespace {

// A level plane whose last hit of each batch reports a negative (invalid) distance while
// `poisoned`.
class PoisonedPlane final : public contact::Ground {
 public:
  void cast_rays(const contact::Ray* rays, contact::RayHit* hits,
                 std::size_t count) const override {
    plane_.cast_rays(rays, hits, count);
    if (!poisoned) return;
    for (std::size_t k = count; k-- > 0;)
      if (hits[k].t_m < rays[k].t_max_m) {
        hits[k].t_m = -1.0;
        return;
      }
  }
  bool may_touch(const contact::Aabb& box_W) const override { return plane_.may_touch(box_W); }
  std::string describe() const override { return "poisoned plane"; }
  bool poisoned = false;

 private:
  contact::PlaneGround plane_{Eigen::Vector3d::UnitZ(), 0.0};
};

// Two steps on soil; in the second, when `poison`, a trial evaluation first whose ground
// returns an invalid ray distance: it must fail with the ground's error and leave no
// trace (the spans it listed are built by the next evaluation, from that one's rays).
std::vector<double> two_steps_on_soil(bool poison) {
  const BeamTyreParams p = soil_tyre();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  terrain::SoilGrid soil(sp, 0.0);
  PoisonedPlane ground;
  BeamTyre tyre(p);
  tyre.set_soil(&soil);
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, p.r_ref_m - 0.012);
  pose.v_W = Eigen::Vector3d(0.5, 0.0, -0.05);
  pose.omega_radps = 0.45 / (p.r_ref_m - 0.012);
  const double dt = 1e-3;
  std::vector<double> out;
  for (int step = 0; step < 2; ++step) {
    pose.p_W += pose.v_W * dt;
    pose.phi_rad += pose.omega_radps * dt;
    if (step == 1 && poison) {
      ground.poisoned = true;
      RimPose trial = pose;  // Newton's first try, deeper (more rays)
      trial.p_W.z() -= 0.004;
      try {
        tyre.evaluate(trial, ground, dt);
        ADD_FAILURE() << "an invalid ray distance was accepted";
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("invalid ray hit distance"), std::string::npos)
            << e.what();
      }
      ground.poisoned = false;
    }
    const BeamResult& r = tyre.evaluate(pose, ground, dt);
    for (int k = 0; k < 3; ++k) out.push_back(r.F_W[k]);
    for (int k = 0; k < 3; ++k) out.push_back(r.M_W[k]);
    out.push_back(r.patch.n_contact);
    tyre.commit(pose, ground, dt);
  }
  for (int e = 0; e < tyre.size(); ++e) out.push_back(tyre.u_m(Dir::r, e));
  return out;
}

TEST(SoilParallel, AnInvalidRayDistanceOnSoilFailsTheEvaluationAndLeavesNoTrace) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    omp_set_num_threads(threads);
    const std::vector<double> clean = two_steps_on_soil(false);
    EXPECT_GT(clean[2], 200.0);  // F_z: the tyre bears on the soil
    EXPECT_TRUE(two_steps_on_soil(true) == clean);
  }
  omp_set_num_threads(1);
}

}  // namespace
}  // namespace bt::beamtire

// The beam tyre's parallel path: 1, 2 and 4 threads give bit-identical evaluations on a
// net large enough for the parallel path to run (and the test checks that every stage's
// region ran), tyres evaluated inside an outer team match the same tyres evaluated one
// after another, and
// the parallel net solve reaches the same equilibrium as the serial one (here: to the
// last bit) on a drop (static press), a pull (rolling with the kinematic friction law)
// and an obstacle (a cleat), plus the closed form of a uniform squeeze (every element
// in contact: the window is the whole periodic ring).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "beamtire/friction_kinematic.h"
#include "beamtire/friction_patch.h"
#include "beamtire/lateral_modes.h"
#include "beamtire/parallel.h"
#include "contact/heightfield_ground.h"
#include "terrain/height_grid.h"
#include "tests/beamtire/drum_ground.h"
#include "tests/beamtire/patch_solve_fixture.h"

namespace bt::beamtire {
namespace {

// The thesis tyre (360 x 3 element stiffnesses) as distributed stiffnesses at N_c x N_l.
BeamTyreParams tyre_at(int nc, int nl, long parallel_min_elements) {
  BeamTyreParams ref;
  ref.n_circ = 360;
  ref.n_lat = 3;
  const DistributedStiffness d = to_distributed(ref.k, ref);
  BeamTyreParams p = ref;
  p.n_circ = nc;
  p.n_lat = nl;
  p.k = to_element(d, p);
  p.parallel_min_elements = parallel_min_elements;
  return p;
}

using test::DrumGround;

// Level ground with a 20 mm cleat, 20 mm long, across the track at x = 0.04 m.
std::unique_ptr<contact::HeightfieldGround> cleat_ground() {
  const int nx = 401, ny = 11;
  const double dx = 0.002, x0 = -0.4;
  std::vector<double> h(static_cast<std::size_t>(nx * ny), 0.0);
  for (int i = 0; i < nx; ++i) {
    const double x = x0 + i * dx;
    if (x >= 0.03 - 1e-12 && x <= 0.05 + 1e-12)
      for (int j = 0; j < ny; ++j) h[static_cast<std::size_t>(i + nx * j)] = 0.02;
  }
  auto grid = std::make_shared<terrain::HeightGrid>(nx, ny, x0, -0.5, dx, 0.1, std::move(h));
  return std::make_unique<contact::HeightfieldGround>(grid);
}

enum class Case { drop, pull, obstacle, drum };

struct Trace {
  std::vector<double> wrench;  // F_W, M_W, dQ/dq per evaluation
  std::vector<double> state;   // u and net forces of every element after the last step
  int contact = 0;
  int sweeps = 0;                            // radial sweeps, summed over the evaluations
  long forks_min = 1L << 62, forks_max = 0;  // OpenMP regions forked per evaluation
};

// Six steps of case c; threads as set by the caller.
Trace run_case(Case c, const BeamTyreParams& p) {
  BeamTyre tyre(p);
  std::unique_ptr<KinematicLaw> law;
  if (c == Case::pull || c == Case::obstacle) {
    FrictionParams fp;
    fp.radius = RollingRadius::fixed;
    fp.rolling_radius_m = p.r_ref_m - 0.010;
    law = std::make_unique<KinematicLaw>(fp, p, false);
    tyre.set_tangential_law(law.get());
  }
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  const DrumGround drum(p.r_ref_m - 0.004);
  std::unique_ptr<contact::HeightfieldGround> cleat;
  const contact::Ground* g = &level;
  if (c == Case::obstacle) g = (cleat = cleat_ground()).get();
  if (c == Case::drum) g = &drum;

  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, p.r_ref_m - 0.010);
  const double dt = 1e-3;
  Trace tr;
  for (int step = 0; step < 6; ++step) {
    if (c == Case::drop) pose.p_W.z() -= 2e-4;  // pressing further down
    if (c == Case::pull || c == Case::obstacle) {
      // Towed at 1 m/s while spinning slower than free rolling (brake slip).
      pose.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
      pose.omega_radps = 0.9 / (p.r_ref_m - 0.010);
      pose.p_W.x() += pose.v_W.x() * dt;
      pose.phi_rad += pose.omega_radps * dt;
    }
    BeamJacobian jac;
    const long f0 = parallel::regions_forked();
    const BeamResult& r = tyre.evaluate(pose, *g, dt, &jac);
    const long forks = parallel::regions_forked() - f0;
    tr.forks_min = std::min(tr.forks_min, forks);
    tr.forks_max = std::max(tr.forks_max, forks);
    for (int k = 0; k < 3; ++k) {
      tr.wrench.push_back(r.F_W[k]);
      tr.wrench.push_back(r.M_W[k]);
    }
    for (int k = 0; k < 16; ++k) tr.wrench.push_back(jac.dQ_dq(k / 4, k % 4));
    tyre.commit(pose, *g, dt);
    tr.contact = r.patch.n_contact;
    tr.sweeps += r.sweeps;
  }
  for (int e = 0; e < tyre.size(); ++e)
    for (Dir d : {Dir::theta, Dir::z, Dir::r}) {
      tr.state.push_back(tyre.u_m(d, e));
      tr.state.push_back(tyre.net_force_N(d, e));
    }
  return tr;
}

Trace run(Case c, const BeamTyreParams& p, int threads) {
  omp_set_num_threads(threads);
  return run_case(c, p);
}

const char* name(Case c) {
  return c == Case::drop       ? "drop"
         : c == Case::pull     ? "pull"
         : c == Case::obstacle ? "obstacle"
                               : "drum";
}

// 2880 x 24 = 69,120 elements: over 2 * kSumChunk elements in contact.
constexpr int kNc = 2880, kNl = 24;

using parallel::Region;
constexpr Region kStages[] = {Region::rays,   Region::frames,   Region::friction,
                              Region::wrench, Region::jacobian, Region::tangential};
const char* stage_name(Region r) {
  return r == Region::rays         ? "rays"
         : r == Region::frames     ? "frames"
         : r == Region::friction   ? "friction"
         : r == Region::wrench     ? "wrench"
         : r == Region::tangential ? "tangential"
                                   : "jacobian";
}

struct Regions {
  long count[static_cast<int>(Region::count)] = {};
  long operator[](Region r) const { return count[static_cast<int>(r)]; }
  long net() const { return (*this)[Region::net_solve]; }
};
Regions regions_now() {
  Regions r;
  for (int k = 0; k < static_cast<int>(Region::count); ++k)
    r.count[k] = parallel::regions_entered(static_cast<Region>(k));
  return r;
}

// Of the six evaluations of a case, at least this many must enter each stage's region
// with a team of two or more: one in six may get a smaller team than asked (a runtime
// may do so; the results are the same), a parallel path that does not run fails.
constexpr int kParallelEvaluations = 5;

// Runs case c on 1, 2 and 4 threads: bit-identical results, and with 2 and 4 threads every
// stage's parallel region ran (with a team of >= 2) at every evaluation, each evaluation
// (its Jacobian included) inside exactly one OpenMP region. The friction stage runs only
// with a law (pull, obstacle).
void expect_bit_identical(const BeamTyreParams& p, Case c, bool expect_net_regions) {
  SCOPED_TRACE(name(c));
  const Trace one = run(c, p, 1);
  EXPECT_GT(one.contact, 2 * parallel::kSumChunk);
  EXPECT_EQ(one.forks_max, 0) << "one thread forked a region";
  for (int threads : {2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Regions r0 = regions_now();
    const Trace many = run(c, p, threads);
    const Regions r1 = regions_now();
    for (Region r : kStages) {
      if ((r == Region::friction || r == Region::tangential) && c == Case::drop) continue;
      EXPECT_GE(r1[r] - r0[r], kParallelEvaluations)
          << "the parallel " << stage_name(r) << " stage did not run";
    }
    if (expect_net_regions) {
      EXPECT_GE(r1.net() - r0.net(), kParallelEvaluations) << "the parallel net solve did not run";
    }
    EXPECT_EQ(many.forks_min, 1) << "an evaluation ran without its parallel region";
    EXPECT_EQ(many.forks_max, 1) << "an evaluation forked more than one parallel region";
    ASSERT_EQ(one.wrench.size(), many.wrench.size());
    EXPECT_TRUE(one.wrench == many.wrench) << "wrench or Jacobian differ from 1 thread";
    EXPECT_TRUE(one.state == many.state) << "element state differs from 1 thread";
  }
}

TEST(BeamTyreParallel, OneTwoAndFourThreadsAreBitIdenticalAndEveryStageRunsInParallel) {
  // The default threshold: every stage's element loops and the net solves' colours run
  // in parallel (the free runs of this net, at most 192 x 24 elements, stay serial).
  const BeamTyreParams p = tyre_at(kNc, kNl, BeamTyreParams{}.parallel_min_elements);
  for (Case c : {Case::drop, Case::pull, Case::obstacle}) expect_bit_identical(p, c, true);
  // Every free run in parallel: the radial and tangential solves too.
  const BeamTyreParams all = tyre_at(kNc, kNl, 0);
  for (Case c : {Case::drop, Case::pull, Case::obstacle}) expect_bit_identical(all, c, true);
  omp_set_num_threads(1);
}

// The tangential stages on a 69k-element pull with the Coulomb-capped kinematic law, on two
// threads: every tangential solve hands its per-element set-up and read-back to the team
// (two stages), a solve answered by scaling the last one does its scaling and read-back
// in one stage; the law's description of the contact set is one friction stage (the
// patch frame's sums come with it), each pass of the Coulomb cap over the contact set one
// more, the uniform-response estimate at most one. A stage that stays serial, or a merged
// one split again, fails the counts.
TEST(BeamTyreParallel, TangentialSolveAndCoulombCapStagesRunOnTheTeam) {
  const BeamTyreParams p = tyre_at(kNc, kNl, BeamTyreParams{}.parallel_min_elements);
  omp_set_num_threads(2);
  for (bool cap : {false, true}) {
    SCOPED_TRACE(cap ? "coulomb" : "kinematic");
    BeamTyre tyre(p);
    FrictionParams fp;
    fp.radius = RollingRadius::fixed;
    fp.rolling_radius_m = p.r_ref_m - 0.010;
    KinematicLaw law(fp, p, cap);
    tyre.set_tangential_law(&law);
    const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
    RimPose pose;
    pose.p_W = Eigen::Vector3d(0.0, 0.0, p.r_ref_m - 0.010);
    pose.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
    const double dt = 1e-3;
    int sliding_steps = 0, scaled = 0;
    for (int step = 0; step < 6; ++step) {
      pose.p_W.x() += pose.v_W.x() * dt;
      // 10 % brake slip (the patch's edges slide under the cap), then a trial spin
      // nearby: the same contact set, a slightly different slip.
      for (double omega : {0.9, 0.9001}) {
        pose.omega_radps = omega / (p.r_ref_m - 0.010);
        const Regions r0 = regions_now();
        const BeamResult r = tyre.evaluate(pose, level, dt);
        const Regions r1 = regions_now();
        ASSERT_GT(r.patch.n_contact, 2 * parallel::kSumChunk);
        const long solves = r.tangential_solves, reused = r.tangential_reused;
        ASSERT_GE(solves, 1);
        EXPECT_EQ(r1[Region::tangential] - r0[Region::tangential], 2 * solves - reused)
            << "step " << step;
        // One direction is solved (no slip angle): with the cap, the law's cap passes
        // are its solves. Besides them, the description (the patch sums with it) and at
        // most one uniform-response estimate: no stage of its own for the sums or dF/dU.
        const long friction = r1[Region::friction] - r0[Region::friction];
        const long passes = cap ? law.solves() : 0;
        EXPECT_GE(friction, 1 + passes) << "step " << step;
        EXPECT_LE(friction, 2 + passes) << "step " << step;
        if (law.sliding_count() > 0) ++sliding_steps;
        scaled += static_cast<int>(reused);
      }
      pose.phi_rad += pose.omega_radps * dt;
      tyre.commit(pose, level, dt);
    }
    if (cap) {
      EXPECT_GE(sliding_steps, 1) << "no element slid: the cap passes were not exercised";
    } else {
      EXPECT_GE(scaled, 1) << "no solve was scaled: the merged scaling stage did not run";
    }
  }
  omp_set_num_threads(1);
}

// The parallel free-run solve does the serial arithmetic: the same equilibrium to the
// last bit, on every net, for every case (closed-form check of the equilibrium itself:
// the uniform squeeze below). The 48-layer net takes its lateral transforms from FFTW
// (LateralModes::automatic), called from both threads at once.
TEST(BeamTyreParallel, ParallelAndSerialSolvesReachTheSameEquilibrium) {
  omp_set_num_threads(2);
  ASSERT_EQ(LateralModes::automatic(48), LateralModes::Method::fftw);
  for (auto [nc, nl] : {std::pair{kNc, kNl}, std::pair{360, 3}, std::pair{1440, 48}}) {
    const BeamTyreParams serial = tyre_at(nc, nl, 1L << 62);
    const BeamTyreParams parallel = tyre_at(nc, nl, 0);  // every free run in parallel
    for (Case c : {Case::drop, Case::pull, Case::obstacle}) {
      SCOPED_TRACE(std::string(name(c)) + " at " + std::to_string(nc * nl) + " elements");
      const Regions r0 = regions_now();
      const Trace a = run(c, serial, 2);
      const Regions r1 = regions_now();
      const Trace b = run(c, parallel, 2);
      const Regions r2 = regions_now();
      EXPECT_EQ(r1.net() - r0.net(), 0);
      EXPECT_GE(r2.net() - r1.net(), kParallelEvaluations);
      EXPECT_EQ(a.sweeps, b.sweeps);
      EXPECT_TRUE(a.wrench == b.wrench);
      EXPECT_TRUE(a.state == b.state);
    }
  }
  omp_set_num_threads(1);
}

// The parallel ray cast lists exactly the elements whose ray meets a level plane within
// r_ref: column i (angle psi = 2 pi i / N_c at zero spin, e_r . z = -sin psi) when
// h / sin psi < r_ref for the hub height h, all N_l of its elements.
TEST(BeamTyreParallel, ParallelRayCastFindsExactlyTheElementsWhoseRayMeetsThePlane) {
  const BeamTyreParams p = tyre_at(kNc, kNl, BeamTyreParams{}.parallel_min_elements);
  // A shallow patch (one ray batch) and a hub at 0.8 r_ref: a fifth of the ring
  // in contact, over several batches of N / 8 rays.
  for (const double h : {p.r_ref_m - 0.010, 0.8 * p.r_ref_m}) {
    int columns = 0;
    for (int i = 0; i < kNc; ++i) {
      const double s = std::sin(2.0 * std::numbers::pi * i / kNc);
      if (s > 0.0 && h / s < p.r_ref_m) ++columns;
    }
    const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      BeamTyre tyre(p);
      RimPose pose;
      pose.p_W = Eigen::Vector3d(0.0, 0.0, h);
      const long r0 = parallel::regions_entered(Region::rays);
      const BeamResult& r = tyre.evaluate(pose, level, 0.0);
      if (threads == 2) {
        EXPECT_GE(parallel::regions_entered(Region::rays) - r0, 1);
      }
      EXPECT_EQ(r.candidates, columns * kNl) << threads << " threads, h " << h;
      EXPECT_LE(r.candidates, r.rays);
    }
  }
  omp_set_num_threads(1);
}

// A vehicle evaluates its tyres at once from inside a parallel loop over the wheels: each
// tyre then runs its stages' blocks serially in the same order (no nested team), so four
// tyres evaluated inside an outer team give the results of the same four evaluated one
// after another outside it (where each stage runs with a team of 2).
TEST(BeamTyreParallel, TyresInsideAnOuterTeamMatchTheSameTyresOneAfterAnother) {
  // 1440 x 12: about 1,600 elements in contact, several chunks per stage; every free
  // run above the threshold.
  const BeamTyreParams p = tyre_at(1440, 12, 0);
  const BeamTyreParams q = tyre_at(720, 24, 0);
  const Case cases[4] = {Case::drop, Case::pull, Case::obstacle, Case::pull};
  const BeamTyreParams* params[4] = {&p, &p, &p, &q};
  omp_set_num_threads(2);
  std::vector<Trace> alone(4), nested(4);
  const Regions r0 = regions_now();
  for (int w = 0; w < 4; ++w) alone[static_cast<std::size_t>(w)] = run_case(cases[w], *params[w]);
  const Regions r1 = regions_now();
  for (Region r : kStages) EXPECT_GE(r1[r] - r0[r], 6) << stage_name(r);
  EXPECT_GE(r1.net() - r0.net(), 6);
  int outer_threads = 0;
#pragma omp parallel for num_threads(4) schedule(static, 1)
  for (int w = 0; w < 4; ++w) {
    if (w == 0) outer_threads = omp_get_num_threads();
    nested[static_cast<std::size_t>(w)] = run_case(cases[w], *params[w]);
  }
  const Regions r2 = regions_now();
  ASSERT_GE(outer_threads, 2);
  // Inside the outer team no stage forked a team of its own, nor did any evaluation.
  for (int k = 0; k < static_cast<int>(Region::count); ++k) EXPECT_EQ(r2.count[k], r1.count[k]);
  for (std::size_t w = 0; w < 4; ++w) EXPECT_EQ(nested[w].forks_max, 0) << "tyre " << w;
  for (std::size_t w = 0; w < 4; ++w) {
    SCOPED_TRACE("tyre " + std::to_string(w));
    EXPECT_GT(alone[w].contact, 2 * parallel::kSumChunk);
    EXPECT_TRUE(alone[w].wrench == nested[w].wrench);
    EXPECT_TRUE(alone[w].state == nested[w].state);
  }
  omp_set_num_threads(1);
}

// An evaluation that fails inside its parallel region (the radial solve capped at one
// sweep does not converge) releases its team and reports the error like the serial path;
// the same tyre then evaluates normally, bit-identical to a fresh one, and its lazy
// Jacobian enters at most one region of its own.
TEST(BeamTyreParallel, AnErrorInsideTheEvaluationsRegionIsRethrownAfterIt) {
  BeamTyreParams capped = tyre_at(kNc, kNl, BeamTyreParams{}.parallel_min_elements);
  capped.max_sweeps = 1;
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, capped.r_ref_m - 0.010);
  std::string serial_error;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    BeamTyre tyre(capped);
    const long f0 = parallel::regions_forked();
    try {
      tyre.evaluate(pose, level, 1e-3);
      ADD_FAILURE() << "a one-sweep radial solve converged";
    } catch (const std::runtime_error& e) {
      if (threads == 1) serial_error = e.what();
      EXPECT_EQ(e.what(), serial_error);
    }
    EXPECT_EQ(parallel::regions_forked() - f0, threads == 1 ? 0 : 1);
  }
  EXPECT_NE(serial_error.find("did not converge"), std::string::npos) << serial_error;
  // After the error the team is usable again.
  const BeamTyreParams p = tyre_at(kNc, kNl, BeamTyreParams{}.parallel_min_elements);
  omp_set_num_threads(2);
  BeamTyre tyre(p);
  const long f1 = parallel::regions_forked();
  const BeamResult r = tyre.evaluate(pose, level, 1e-3);
  EXPECT_EQ(parallel::regions_forked() - f1, 1);
  BeamJacobian lazy;
  tyre.jacobian(lazy);
  EXPECT_LE(parallel::regions_forked() - f1, 2);
  omp_set_num_threads(1);
  BeamTyre fresh(p);
  BeamJacobian jac1;
  const BeamResult r1 = fresh.evaluate(pose, level, 1e-3, &jac1);
  EXPECT_TRUE(r.F_W == r1.F_W);
  EXPECT_TRUE(r.M_W == r1.M_W);
  EXPECT_TRUE(lazy.dQ_dq == jac1.dQ_dq);
}

// On a large net the patch frame's sums and the uniform response run in a team (their
// friction regions are entered) and give the closed forms: the plane's normal, the hub
// height as loaded radius, the summed load; rho = k_0 inside the patch and
// k_0 + k_c (1 - lambda) on its two edge columns (cosh a = 1 + k_0 / (2 k_c), lambda = e^-a),
// the same bits on 1 and 2 threads.
TEST(BeamTyreParallel, PatchFrameAndUniformResponseRunInATeamWithTheClosedForms) {
  const int nl = 12, c0 = 100, c1 = 499;
  const BeamTyreParams p = tyre_at(1440, nl, BeamTyreParams{}.parallel_min_elements);
  const PatchSolve s(nl, c0, c1, 0.29);
  const int n = s.count();
  const DirectionStiffness k = direction(p.k, Dir::theta);
  const double a = std::acosh(1.0 + k.k_0 / (2.0 * k.k_c));
  const double edge = k.k_0 + k.k_c * (1.0 - std::exp(-a));
  std::vector<std::vector<double>> rho(2, std::vector<double>(static_cast<std::size_t>(n)));
  const std::vector<std::uint8_t> all(static_cast<std::size_t>(n), 1);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const long r0 = parallel::regions_entered(Region::friction);
    const PatchFrame f = patch_frame(s, true);
    UniformResponse resp(p);
    auto& r = rho[static_cast<std::size_t>(threads - 1)];
    resp.compute(s, Dir::theta, all.data(), r.data());
    if (threads == 2) {
      EXPECT_EQ(parallel::regions_entered(Region::friction) - r0, 2);
    }
    EXPECT_EQ(f.n_W, Eigen::Vector3d::UnitZ());
    EXPECT_DOUBLE_EQ(f.loaded_radius_m, 0.29);
    EXPECT_EQ(f.load_N, 10.0 * n);
    for (int q = 0; q < n; ++q) {
      const int i = s.element(q).i;
      const double expect = (i == c0 || i == c1) ? edge : k.k_0;
      EXPECT_NEAR(r[static_cast<std::size_t>(q)], expect, 1e-9 * expect) << q;
    }
  }
  EXPECT_TRUE(rho[0] == rho[1]);
  // Both directions in one pass: the numbers of one call per direction, for a set with
  // members and non-members (every third element).
  omp_set_num_threads(2);
  std::vector<std::uint8_t> some(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) some[static_cast<std::size_t>(q)] = q % 3 != 0;
  UniformResponse resp(p);
  std::vector<double> one[2][2], both[2][2];  // [dir][rho, transmit]
  for (auto* v : {&one, &both})
    for (auto& dv : *v)
      for (auto& x : dv) x.assign(static_cast<std::size_t>(n), -1.0);
  for (int d = 0; d < 2; ++d)
    resp.compute(s, static_cast<Dir>(d), some.data(), one[d][0].data(), one[d][1].data());
  double* const r2[2] = {both[0][0].data(), both[1][0].data()};
  double* const t2[2] = {both[0][1].data(), both[1][1].data()};
  resp.compute_both(s, some.data(), r2, t2);
  for (int d = 0; d < 2; ++d)
    for (int v = 0; v < 2; ++v) EXPECT_TRUE(one[d][v] == both[d][v]) << d << " " << v;
  omp_set_num_threads(1);
}

// The uniform squeeze by delta has the closed form u_r = -delta, f_r = -k_0 delta at
// every element (no connecting beam is stretched); the window is the whole periodic
// ring, solved with the parallel free runs enabled.
TEST(BeamTyreParallel, UniformSqueezeMatchesTheClosedForm) {
  const BeamTyreParams p = tyre_at(kNc, kNl, 0);
  const Trace t = run(Case::drum, p, 2);
  const double k0 = p.k.r_axial_Npm, delta = 0.004;
  const std::size_t n = static_cast<std::size_t>(p.n_circ * p.n_lat);
  ASSERT_EQ(t.state.size(), 6 * n);
  for (std::size_t e = 0; e < n; e += 997) {
    EXPECT_NEAR(t.state[6 * e + 4], -delta, 1e-12);
    EXPECT_NEAR(t.state[6 * e + 5], -k0 * delta, 1e-9 * k0 * delta);
  }
  omp_set_num_threads(1);
}

}  // namespace
}  // namespace bt::beamtire

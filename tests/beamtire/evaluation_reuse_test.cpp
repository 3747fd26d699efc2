// What an evaluation keeps from the last one, each against the path that does not keep it:
//  - the ray window (BeamTyreParams::ray_window): rays of the columns near the last
//    evaluation's candidates cast without a sector test, the rest of the ring culled in two
//    sectors. The same rays meet the ground as with every sector culled from the top;
//  - the radial window (BeamTyreParams::keep_radial_window), kept when its seeds are the
//    last ones: the window a build would give;
//  - the uniform response (UniformResponse), copied when the contact elements, the set and
//    the outputs asked for are the last call's.
// So a tyre with them and one without, driven through the same poses, give bit-identical
// results; they only save work (counted).
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "beamtire/friction_kinematic.h"
#include "beamtire/friction_patch.h"
#include "tests/beamtire/patch_solve_fixture.h"

namespace bt::beamtire {
namespace {

BeamTyreParams thesis_pull_tyre(bool keep) {
  BeamTyreParams p;
  p.n_circ = 360;
  p.n_lat = 3;
  p.ray_window = keep;
  p.keep_windows = keep;
  return p;
}

// A rolling hub with small height changes, then jumps the window cannot follow: a deeper
// hub (the patch outgrows the window), a large spin step, a jump along x, a camber.
std::vector<RimPose> poses() {
  std::vector<RimPose> out;
  RimPose q;
  q.p_W = Eigen::Vector3d(0.0, 0.0, 0.295);
  for (int k = 0; k < 400; ++k) {
    q.p_W.x() = 0.0005 * k;
    q.p_W.z() = 0.295 + 0.001 * std::sin(0.05 * k);
    q.phi_rad = 0.0017 * k * k / 400.0;  // spinning up
    out.push_back(q);
  }
  q.p_W.z() -= 0.008;
  out.push_back(q);
  q.phi_rad += 1.0;
  out.push_back(q);
  q.p_W.x() += 0.05;
  out.push_back(q);
  q.R_WC = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  out.push_back(q);
  q.p_W.z() += 0.08;  // lifted off: no candidates
  out.push_back(q);
  q.p_W.z() -= 0.08;
  out.push_back(q);
  return out;
}

void expect_same(const BeamTyre& a, const BeamTyre& b, const BeamResult& ra, const BeamResult& rb,
                 std::size_t k) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(ra.F_W[c], rb.F_W[c]) << "pose " << k;
    EXPECT_EQ(ra.M_W[c], rb.M_W[c]) << "pose " << k;
  }
  EXPECT_EQ(ra.candidates, rb.candidates) << "pose " << k;
  EXPECT_EQ(ra.patch.n_contact, rb.patch.n_contact) << "pose " << k;
  EXPECT_EQ(a.contact_elements(), b.contact_elements()) << "pose " << k;
  for (int e = 0; e < a.size(); ++e) ASSERT_EQ(a.u_m(Dir::r, e), b.u_m(Dir::r, e)) << k;
}

// Returns the sectors tested with and without the window.
std::pair<long, long> run_both(const contact::Ground& ground) {
  BeamTyre on(thesis_pull_tyre(true)), off(thesis_pull_tyre(false));
  const std::vector<RimPose> qs = poses();
  long sectors_on = 0, sectors_off = 0;
  int windowed = 0, fallback = 0, kept = 0;
  for (std::size_t k = 0; k < qs.size(); ++k) {
    const BeamResult ra = on.evaluate(qs[k], ground, 0.001);
    const BeamResult rb = off.evaluate(qs[k], ground, 0.001);
    expect_same(on, off, ra, rb, k);
    EXPECT_FALSE(rb.ray_window);
    EXPECT_EQ(rb.windows_kept, 0);
    kept += ra.windows_kept;
    sectors_on += ra.sectors;
    sectors_off += rb.sectors;
    windowed += ra.ray_window ? 1 : 0;
    // With the window, more than the two sectors beside it: they touched and were split.
    if (ra.ray_window && ra.sectors > 2) ++fallback;
  }
  // Every evaluation after the first starts from the window (there was always a patch
  // before, except after the lift-off pose).
  EXPECT_EQ(windowed, static_cast<int>(qs.size()) - 2);
  EXPECT_LT(sectors_on, sectors_off);
  // The jumps outgrew the window at least once: the fallback ran and still agreed.
  EXPECT_GE(fallback, 1);
  // Rolling slowly, most evaluations find the last candidate columns again.
  EXPECT_GT(kept, static_cast<int>(qs.size()) / 4);
  return {sectors_on, sectors_off};
}

// On level ground the two sectors beside the window stay clear of it while rolling: about
// two sector tests per evaluation instead of about 35.
TEST(EvaluationReuse, RayWindowSameResultAsCullingEverySectorOnALevelPlane) {
  const auto [on, off] = run_both(contact::PlaneGround(Eigen::Vector3d::UnitZ(), 0.0));
  EXPECT_LT(5 * on, off);
}

// On a slope the world box of a long arc beside the window reaches below the ground, so
// the sectors are split as without the window (the fallback, every evaluation): same
// result, still fewer tests.
TEST(EvaluationReuse, RayWindowSameResultAsCullingEverySectorOnAnInclinedPlane) {
  run_both(contact::PlaneGround(Eigen::Vector3d(-0.08, 0.05, 1.0).normalized(), 0.002));
}

// The kinematic-law pull of two tyres side by side over `steps` steps of 1 ms (Newton's two
// evaluations of a step, then the commit of the second), the hub bobbing by dz_m; `check`
// sees each pair of evaluations, after expect_same and the tangential displacements.
template <class Check>
void pull_side_by_side(const BeamTyreParams& pa, const BeamTyreParams& pb, int steps, double dz_m,
                       Check check) {
  FrictionParams fp;
  fp.radius = RollingRadius::fixed;
  KinematicLaw law_a(fp, pa, false), law_b(fp, pb, false);
  BeamTyre a(pa), b(pb);
  a.set_tangential_law(&law_a);
  b.set_tangential_law(&law_b);
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  const double dt = 0.001;
  RimPose q;
  q.v_W = Eigen::Vector3d(0.5, 0.0, 0.0);
  for (int k = 0; k < steps; ++k) {
    q.p_W = Eigen::Vector3d(0.5 * dt * k, 0.0, 0.295 + dz_m * std::sin(0.05 * k));
    q.omega_radps = 1.695 * (1.0 - std::exp(-k / 100.0));
    q.phi_rad += q.omega_radps * dt;
    for (double w : {1.001, 1.0}) {
      RimPose t = q;
      t.omega_radps *= w;
      const BeamResult ra = a.evaluate(t, level, dt);
      const BeamResult rb = b.evaluate(t, level, dt);
      expect_same(a, b, ra, rb, static_cast<std::size_t>(k));
      for (int e = 0; e < a.size(); ++e)
        ASSERT_EQ(a.u_m(Dir::theta, e), b.u_m(Dir::theta, e)) << k << " " << e;
      check(ra, rb, k);
    }
    a.commit(q, level, dt);
    b.commit(q, level, dt);
  }
}

// The thesis pull's tyre with the kinematic law, towed at 0.5 m/s while its spin rises
// from 0 to v / r, each pose committed: the tangential solves scale their last solution
// while the contact set stays, and then keep its window too.
TEST(EvaluationReuse, KinematicLawPullSameWithAndWithoutKeptWindows) {
  long kept = 0, reused = 0, evaluations = 0;
  pull_side_by_side(thesis_pull_tyre(true), thesis_pull_tyre(false), 300, 0.0,
                    [&](const BeamResult& ra, const BeamResult& rb, int) {
                      EXPECT_EQ(rb.windows_kept, 0);
                      kept += ra.windows_kept;
                      reused += ra.tangential_reused;
                      ++evaluations;
                    });
  // Most tangential solves scaled the last solution; each of those kept its window, on top
  // of at most one radial window per evaluation.
  EXPECT_GT(reused, evaluations / 2);
  EXPECT_GE(kept, reused);
  EXPECT_GT(kept, evaluations);
}

// The net solves' clean-step skip on a whole tyre: the kinematic-law pull gives the same
// bits and sweep counts with every sweep step relaxed, and skips.
TEST(EvaluationReuse, KinematicLawPullSameWithAndWithoutCleanStepSkip) {
  BeamTyreParams full = thesis_pull_tyre(true);
  full.skip_clean_steps = false;
  long skipped = 0;
  pull_side_by_side(thesis_pull_tyre(true), full, 200, 0.0005,
                    [&](const BeamResult& ra, const BeamResult& rb, int k) {
                      EXPECT_EQ(ra.sweeps, rb.sweeps) << k;
                      EXPECT_EQ(rb.clean_skipped, 0);
                      skipped += ra.clean_skipped;
                    });
  // The sweeps after the first of a solve find clean steps to skip: at least five per
  // evaluation on average (about 17 here).
  EXPECT_GT(skipped, 200 * 2 * 5);
}

// Outputs [dir][rho, transmit] of compute_both on a fresh object and on `kept`; `both`:
// both directions asked for, else theta only.
struct Response {
  std::vector<double> v[2][2];
};
Response respond(UniformResponse& r, const TangentialSolve& s, const std::vector<std::uint8_t>& in,
                 bool both) {
  Response out;
  for (auto& d : out.v)
    for (auto& x : d) x.assign(static_cast<std::size_t>(s.count()), -1.0);
  double* const rho[2] = {out.v[0][0].data(), both ? out.v[1][0].data() : nullptr};
  double* const tr[2] = {out.v[0][1].data(), both ? out.v[1][1].data() : nullptr};
  r.compute_both(s, in.data(), rho, tr);
  return out;
}

void expect_fresh(UniformResponse& kept, const BeamTyreParams& p, const TangentialSolve& s,
                  const std::vector<std::uint8_t>& in, bool both, long reused) {
  UniformResponse fresh(p);
  const Response a = respond(kept, s, in, both), b = respond(fresh, s, in, both);
  for (int d = 0; d < 2; ++d)
    for (int v = 0; v < 2; ++v) EXPECT_TRUE(a.v[d][v] == b.v[d][v]) << d << " " << v;
  EXPECT_EQ(kept.reused(), reused);
  EXPECT_EQ(fresh.reused(), 0);
}

TEST(EvaluationReuse, UniformResponseCopiedOnlyForTheLastSetAndOutputs) {
  const BeamTyreParams p = thesis_pull_tyre(true);
  const PatchSolve s(p.n_lat, 80, 109, 0.29), shifted(p.n_lat, 81, 110, 0.29);
  std::vector<std::uint8_t> in(static_cast<std::size_t>(s.count()));
  for (std::size_t k = 0; k < in.size(); ++k) in[k] = k % 7 != 3;
  UniformResponse kept(p);
  expect_fresh(kept, p, s, in, true, 0);
  expect_fresh(kept, p, s, in, true, 1);         // the same call: copied
  expect_fresh(kept, p, s, in, false, 1);        // fewer outputs asked for
  expect_fresh(kept, p, s, in, false, 2);        // ... and again: copied
  expect_fresh(kept, p, shifted, in, false, 2);  // other elements, same count
  in[5] = 0;
  expect_fresh(kept, p, shifted, in, false, 2);  // one member less
  in[5] = 7;                                     // a member again (any nonzero flag)
  expect_fresh(kept, p, shifted, in, false, 2);
  expect_fresh(kept, p, shifted, in, false, 3);
}

}  // namespace
}  // namespace bt::beamtire

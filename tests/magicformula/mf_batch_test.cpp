// The batch path (MfModel::evaluate_batch: the evaluation stages over blocks of points
// with SLEEF's vector elementary functions) against the one-point path (the C
// library's functions) on a dense grid of every shipped file: loads from 0 to beyond
// FZMAX, slips inside and beyond the [*_RANGE] limits, camber, pressure, turn slip,
// low and negative speeds, given and estimated spin, both sides, limits on and off.
// Both paths evaluate the same expressions with elementary functions accurate to about
// one ULP, so they agree to rounding: 1e-12 relative (see the test for values that
// pass through zero).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "magicformula/mf_model.h"
#include "magicformula/mf_property_file.h"

namespace bt::mf {
namespace {

std::vector<std::string> shipped_files() {
  std::vector<std::string> v;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(BT_SOURCE_DIR) + "/examples/tir")) {
    if (e.path().extension() == ".tir") v.push_back(e.path().string());
  }
  v.push_back(std::string(BT_SOURCE_DIR) + "/examples/thesis_205_60R15.tire");
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<MfInput> dense_grid(const MfParams& p) {
  std::vector<MfInput> g;
  const double F0 = p.FNOMIN;
  for (double fz : {0.0, 0.05 * F0, 0.5 * F0, F0, 1.8 * F0, 6.0 * F0}) {
    for (double k : {-1.2, -0.3, -0.05, 0.0, 0.02, 0.15, 0.9}) {
      for (double a : {-0.6, -0.2, -0.03, 0.0, 0.05, 0.3}) {
        for (double c : {-0.2, 0.0, 0.04, 0.3}) {
          // (phit, Vx, p, omega): plain, turn slip, creeping, reversing, given spin and
          // pressures inside and beyond the range.
          const double cases[][4] = {{0, 16.7, 0, 0},  {0.3, 16.7, 0, 0},    {0, 0.2, 0, 0},
                                     {0, -5, 0, 0},    {0, 16.7, 1.5e5, 60}, {-0.5, 3, 2.6e5, 0},
                                     {0, 16.7, 4e5, 0}};
          for (const auto& cs : cases) {
            MfInput in;
            in.Fz_N = fz;
            in.kappa = k;
            in.alpha_rad = a;
            in.gamma_rad = c;
            in.phit_1pm = cs[0];
            in.Vx_mps = cs[1];
            in.p_Pa = cs[2];
            in.omega_radps = cs[3];
            g.push_back(in);
          }
        }
      }
    }
  }
  return g;
}

std::vector<double> channels(const MfOutput& o) {
  return {o.Fx_N,
          o.Fy_N,
          o.Mx_Nm,
          o.My_Nm,
          o.Mz_Nm,
          o.Re_m,
          o.rho_m,
          o.Rl_m,
          o.a_m,
          o.b_m,
          o.t_m,
          o.Mzr_Nm,
          o.mux,
          o.muy,
          o.Kxk_N,
          o.Kya_Nprad,
          o.Cx_Npm,
          o.Cy_Npm,
          o.Cz_Npm,
          o.sigmax_m,
          o.sigmay_m,
          o.omega_used_radps,
          o.Fz_used_N,
          o.kappa_used,
          o.alpha_used_rad,
          o.gamma_used_rad,
          o.p_used_Pa};
}

std::vector<MfOptions> option_sets() {
  std::vector<MfOptions> v(6);
  v[1].turn_slip = true;
  v[2].limits = false;
  v[3].book_slip = true;
  v[4].mount = MfOptions::Mount::right;
  v[5].turn_slip = true;
  v[5].limits = false;
  v[5].mount = MfOptions::Mount::left;
  return v;
}

TEST(MfBatch, AgreesWithTheOnePointPathOnADenseGridOfEveryFile) {
  double worst = 0.0;
  std::string worst_where;
  for (const std::string& path : shipped_files()) {
    const MfModel m(load_property_file(path).params);
    const std::vector<MfInput> grid = dense_grid(m.params());
    for (const MfOptions& opt : option_sets()) {
      std::vector<MfOutput> batch(grid.size());
      m.evaluate_batch(grid.data(), grid.size(), batch.data(), opt);
      std::vector<std::vector<double>> one;
      std::vector<double> scale(channels(MfOutput{}).size(), 0.0);
      for (const MfInput& in : grid) {
        one.push_back(channels(m.evaluate(in, opt)));
        for (std::size_t c = 0; c < scale.size(); ++c)
          scale[c] = std::max(scale[c], std::abs(one.back()[c]));
      }
      for (std::size_t i = 0; i < grid.size(); ++i) {
        const std::vector<double> b = channels(batch[i]);
        for (std::size_t c = 0; c < b.size(); ++c) {
          const double s = one[i][c];
          ASSERT_TRUE(std::isfinite(s) == std::isfinite(b[c])) << path << " point " << i;
          if (!std::isfinite(s)) continue;
          // Relative to the value; where the value passes through zero (a sum of
          // terms that cancel), relative to 1e-3 of the channel's largest magnitude
          // over the grid.
          const double ref = std::max(std::abs(s), 1e-3 * scale[c]);
          const double err = ref > 0.0 ? std::abs(b[c] - s) / ref : std::abs(b[c] - s);
          if (err > worst) {
            worst = err;
            worst_where = path + " point " + std::to_string(i) + " channel " + std::to_string(c);
          }
          ASSERT_LE(err, 1e-12) << path << " point " << i << " channel " << c << ": batch " << b[c]
                                << " one-point " << s;
        }
      }
    }
  }
  std::printf("largest relative difference batch / one-point: %.3g (%s)\n", worst,
              worst_where.c_str());
  // The comparison must have seen rounding differences, else the batch path is not
  // the vector one (the two paths share the stage code; only the functions differ).
  EXPECT_GT(worst, 0.0);
}

TEST(MfBatch, APointsResultDoesNotDependOnItsPlaceInTheBatch) {
  const MfModel m(
      load_property_file(std::string(BT_SOURCE_DIR) + "/examples/tir/MagicFormula62_Parameters.tir")
          .params);
  const std::vector<MfInput> grid = dense_grid(m.params());
  std::vector<MfOutput> all(grid.size());
  m.evaluate_batch(grid.data(), grid.size(), all.data());
  for (std::size_t start : {std::size_t{3}, std::size_t{101}}) {
    std::vector<MfOutput> part(13);
    m.evaluate_batch(grid.data() + start, part.size(), part.data());
    for (std::size_t i = 0; i < part.size(); ++i) {
      EXPECT_EQ(channels(part[i]), channels(all[start + i])) << start + i;
    }
  }
  m.evaluate_batch(grid.data(), 0, all.data());  // empty batch: nothing to do
}

}  // namespace
}  // namespace bt::mf

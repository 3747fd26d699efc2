// `mf-fit` at library level: data generated from each example .tir on a realistic grid
// (several loads, cambers, pressures; pure and combined slip) with 1.5 % noise is fitted
// back from a perturbed start, and from generic start values; the fitted curves must lie
// within 1 % (RMS, of the channel's peak) of the generating, noise-free curves over the
// data range, and within the noise of the data. The .tir writer round-trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "magicformula/mf_fit.h"
#include "magicformula/mf_tir_reader.h"
#include "magicformula/mf_tir_writer.h"

namespace bt::mf {
namespace {

std::string tir(const std::string& name) {
  const char* src = std::getenv("BT_SOURCE_DIR");
  return std::string(src ? src : BT_SOURCE_DIR) + "/examples/tir/" + name;
}

// A flat-track style test programme: pure kappa and alpha sweeps at 3 loads, 2 cambers
// (2 pressures for 6.x files), combined kappa sweeps at 3 slip angles (nominal camber
// and pressure). Noise: normal, 1.5 % of each value (seeded, so the test is repeatable).
struct Generated {
  std::vector<MfMeasurement> data;   // noisy
  std::vector<MfMeasurement> truth;  // noise-free
};
Generated generate(const MfParams& p) {
  // As mf-eval evaluates (E <= 1 and the other limits), without clamping to the ranges.
  const MfModel m(without_ranges(p));
  std::mt19937 rng(12345);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double Fz0 = p.FNOMIN;
  std::vector<double> pressures = {p.NOMPRES};
  if (p.version != MfVersion::mf52) pressures.push_back(0.85 * p.NOMPRES);
  Generated g;
  auto add = [&](double fz, double k, double a, double gam, double pr) {
    MfMeasurement t;
    t.in.Fz_N = fz;
    t.in.kappa = k;
    t.in.alpha_rad = a;
    t.in.gamma_rad = gam;
    t.in.p_Pa = pr;
    t.in.Vx_mps = p.LONGVL;
    const MfOutput r = m.evaluate_forces(t.in, {});
    t.Fx_N = r.Fx_N;
    t.Fy_N = r.Fy_N;
    t.Mz_Nm = r.Mz_Nm;
    t.Mx_Nm = r.Mx_Nm;
    MfMeasurement n = t;
    n.Fx_N *= 1.0 + 0.015 * unit(rng);
    n.Fy_N *= 1.0 + 0.015 * unit(rng);
    n.Mz_Nm *= 1.0 + 0.015 * unit(rng);
    n.Mx_Nm *= 1.0 + 0.015 * unit(rng);
    g.truth.push_back(t);
    g.data.push_back(n);
  };
  for (double pr : pressures) {
    for (double fz : {0.5 * Fz0, 1.0 * Fz0, 1.5 * Fz0}) {
      for (double gam : {0.0, 0.06}) {
        for (int i = 0; i <= 16; ++i) add(fz, -0.24 + 0.03 * i, 0.0, gam, pr);
        for (int i = 0; i <= 16; ++i) add(fz, 0.0, -0.2 + 0.025 * i, gam, pr);
      }
    }
  }
  for (double fz : {0.5 * Fz0, 1.0 * Fz0, 1.5 * Fz0}) {
    for (double a : {-0.08, 0.04, 0.1}) {
      for (int i = 0; i <= 10; ++i) {
        if (i != 5) add(fz, -0.2 + 0.04 * i, a, 0.0, p.NOMPRES);
      }
    }
  }
  return g;
}

// RMS of (fitted - generating) over the grid, per channel, as a fraction of the peak
// |generating| value; and RMS of (fitted - data) over RMS of (generating - data).
struct Errors {
  double curve[4] = {0, 0, 0, 0};
  double noise_ratio[4] = {0, 0, 0, 0};
};
Errors errors(const MfParams& fitted, const Generated& g) {
  const MfModel m(without_ranges(fitted));
  Errors e;
  const MfChannel ch[4] = {MfChannel::fx, MfChannel::fy, MfChannel::mz, MfChannel::mx};
  for (int c = 0; c < 4; ++c) {
    double s2 = 0, peak = 0, d_fit = 0, d_true = 0;
    for (std::size_t i = 0; i < g.data.size(); ++i) {
      const double f = modelled(m.evaluate_forces(g.data[i].in, {}), ch[c]);
      const double t = measured(g.truth[i], ch[c]);
      const double y = measured(g.data[i], ch[c]);
      s2 += (f - t) * (f - t);
      peak = std::max(peak, std::abs(t));
      d_fit += (f - y) * (f - y);
      d_true += (t - y) * (t - y);
    }
    e.curve[c] = std::sqrt(s2 / static_cast<double>(g.data.size())) / peak;
    e.noise_ratio[c] = std::sqrt(d_fit / d_true);
  }
  return e;
}

// The generating file with every coefficient the fit determines moved by +-15..25 %.
MfParams perturbed(const MfParams& p) {
  MfParams q = p;
  int i = 0;
  for (const auto& f : MfParams::fields()) {
    const std::string n = f.name;
    const bool fitted = (n.rfind("P", 0) == 0 && n.size() == 4 && n[1] != 'T') ||
                        n.rfind("QBZ", 0) == 0 || n.rfind("QCZ", 0) == 0 ||
                        n.rfind("QDZ", 0) == 0 || n.rfind("QEZ", 0) == 0 ||
                        n.rfind("QHZ", 0) == 0 || n.rfind("R", 0) == 0;
    if (!fitted || n.rfind("RIM", 0) == 0) continue;
    q.*(f.field) *= (i++ % 2 == 0) ? 1.2 : 0.85;
  }
  q.PCX1 = std::min(q.PCX1, 1.95);
  q.PCY1 = std::min(q.PCY1, 1.95);
  return q;
}

void expect_recovered(const MfParams& gen, const MfParams& start, bool data_start, bool mx) {
  const Generated g = generate(gen);
  MfFitOptions opt;
  opt.max_iterations = 60;
  opt.data_start = data_start;
  const MfFitResult r = fit_mf(g.data, start, opt);
  for (const auto& gr : r.groups) {
    SCOPED_TRACE(gr.name);
    EXPECT_GT(gr.points, 0u);
    EXPECT_TRUE(gr.fitted) << gr.termination;
    EXPECT_LE(gr.final_rms, gr.initial_rms * (1 + 1e-12));
  }
  const Errors e = errors(r.params, g);
  const char* names[4] = {"Fx", "Fy", "Mz", "Mx"};
  for (int c = 0; c < (mx ? 4 : 3); ++c) {
    SCOPED_TRACE(names[c]);
    EXPECT_LT(e.curve[c], 0.01);  // within 1 % RMS of the generating curves
    // Within the noise of the data: the fit's residual RMS is the noise RMS plus at most
    // 5 % for forces, 25 % for the moments (with noise proportional to the value, the
    // near-zero moments of the kappa sweeps carry almost none, so any model difference
    // counts there in full).
    EXPECT_LT(e.noise_ratio[c], c < 2 ? 1.05 : 1.25);
  }
  // The data's ranges become the file's validity ranges.
  EXPECT_DOUBLE_EQ(r.params.FZMIN, 0.5 * gen.FNOMIN);
  EXPECT_DOUBLE_EQ(r.params.KPUMAX, 0.24);
}

TEST(MfFit, Mf61RecoveredFromPerturbedStart) {
  const MfParams p = load_tir(tir("MagicFormula61_Parameters.tir"));
  expect_recovered(p, perturbed(p), false, true);
}

TEST(MfFit, Mf62RecoveredFromPerturbedStart) {
  const MfParams p = load_tir(tir("MagicFormula62_Parameters.tir"));
  expect_recovered(p, perturbed(p), false, true);
}

TEST(MfFit, Mf52RecoveredFromPerturbedStart) {
  const MfParams p = load_tir(tir("MagicFormula52_Parameters.tir"));
  expect_recovered(p, perturbed(p), false, true);
}

TEST(MfFit, GenericStartConverges) {
  // No start file: generic coefficients, R0 = 0.3 m, shape read off the data. Mx is
  // not required here (its sine term cannot move from a zero start).
  const MfParams p = load_tir(tir("MagicFormula61_Parameters.tir"));
  const Generated g = generate(p);
  MfParams start = default_start(MfVersion::mf61, g.data);
  EXPECT_GT(std::abs(start.PKY1 - p.PKY1), 5.0);  // genuinely far from the truth
  expect_recovered(p, start, true, false);
}

TEST(MfFit, FittedFileEvaluatesEveryChannelUnmirrored) {
  // A start that asks for lateral forces only, mirrored (USE_MODE = -12): the fit uses
  // the plain combined-slip equations, and the fitted file says so (14: combined, with
  // the start's relaxation digit), so F_x is not zeroed and nothing is mirrored.
  MfParams start = load_tir(tir("MagicFormula52_Parameters.tir"));
  start.use_mode = {-12, true, MfSlipForces::lateral, true, 2, 1};
  std::vector<MfMeasurement> data;
  const MfModel m(load_tir(tir("MagicFormula52_Parameters.tir")));
  for (int i = 0; i < 12; ++i) {
    MfMeasurement d;
    d.in.Fz_N = 4000.0;
    d.in.alpha_rad = -0.15 + 0.025 * i;
    d.in.Vx_mps = 16.7;
    d.Fy_N = m.evaluate_forces(d.in).Fy_N;
    data.push_back(d);
  }
  const MfFitResult r = fit_mf(data, start);
  EXPECT_EQ(r.params.use_mode.slip, MfSlipForces::combined);
  EXPECT_FALSE(r.params.use_mode.mirrored);
  EXPECT_EQ(r.params.use_mode.value, 14);
  const MfParams back = params_from_tir(parse_tir_text(tir_text(r.params), "fit.tir"));
  EXPECT_EQ(back.use_mode.slip, MfSlipForces::combined);
  EXPECT_FALSE(back.use_mode.mirrored);
  EXPECT_NEAR(MfModel(back).evaluate_forces(data[2].in).Fy_N, data[2].Fy_N,
              0.01 * std::abs(data[2].Fy_N));
}

TEST(MfTirWriter, RoundTripsEveryCoefficient) {
  for (const char* f : {"MagicFormula61_Parameters.tir", "MagicFormula62_Parameters.tir",
                        "MagicFormula52_Parameters.tir", "chrono_335_65R22_5_G275MSA_60psi.tir"}) {
    SCOPED_TRACE(f);
    const MfParams p = load_tir(tir(f));
    const MfParams q = params_from_tir(parse_tir_text(tir_text(p, {"round trip"}), "rt.tir"));
    EXPECT_EQ(q.version, p.version);
    EXPECT_EQ(q.use_mode.value, p.use_mode.value);
    EXPECT_EQ(q.friction_ellipse, p.friction_ellipse);
    for (const auto& fi : MfParams::fields()) {
      SCOPED_TRACE(fi.name);
      const double a = p.*(fi.field), b = q.*(fi.field);
      if (std::isinf(a)) {
        EXPECT_EQ(a, b);
      } else if (p.version == MfVersion::mf52 &&
                 (std::string(fi.name) == "NOMPRES" || std::string(fi.name) == "INFLPRES")) {
        continue;  // 5.2 has no pressure model: not written
      } else {
        EXPECT_NEAR(b, a, 1e-14 * std::abs(a));
      }
    }
  }
}

}  // namespace
}  // namespace bt::mf

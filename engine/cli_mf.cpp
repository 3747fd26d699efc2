// `beamtire mf-eval` and `beamtire mf-curves`: the steady-state Magic Formula as a batch
// evaluator (the job MF users run most) and as force-slip plot data.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/cli_commands.h"
#include "magicformula/mf_diagnose.h"
#include "magicformula/mf_input_grid.h"
#include "magicformula/mf_model.h"
#include "magicformula/mf_property_file.h"
#include "magicformula/mf_tir_reader.h"
#include "terrain/text_io.h"

namespace bt::engine {
namespace {

constexpr int kNumInputs = mf::kMfGridColumns;

// Steady-state evaluation of many points through the batch path. For a .tire file
// M_y is the 2006 rolling resistance (A.5.63), which MF 6.1 has no form for, exactly as
// the MF tyre on the rig (magicformula/mf_tyre.cpp) computes it, so mf-eval and the rig
// agree on the same file.
std::vector<mf::MfOutput> evaluate_points(const mf::MfModel& model, const mf::MfPropertyFile& f,
                                          const std::vector<mf::MfInput>& in,
                                          const mf::MfOptions& opt) {
  std::vector<mf::MfOutput> out(in.size());
  model.evaluate_batch(in.data(), in.size(), out.data(), opt);
  for (std::size_t i = 0; i < in.size(); ++i) {
    mf::MfOutput& r = out[i];
    r.My_Nm = f.rolling_resistance_Nm(in[i].Fz_N, r.Fx_N, r.Re_m * r.omega_used_radps, r.My_Nm);
  }
  return out;
}

struct MfCommonArgs {
  std::string tir;
  std::vector<std::string> tirs;  // mf-curves: several files
  std::string output;
  bool turn_slip = false;
  bool no_limits = false;
  bool book_slip = false;
  bool strict = false;
  std::string side = "file";
};

mf::MfOptions options_of(const MfCommonArgs& a) {
  mf::MfOptions o;
  o.turn_slip = a.turn_slip;
  o.limits = !a.no_limits;
  o.book_slip = a.book_slip;
  if (a.side == "left") o.mount = mf::MfOptions::Mount::left;
  if (a.side == "right") o.mount = mf::MfOptions::Mount::right;
  return o;
}

void add_common(CLI::App* cmd, MfCommonArgs& a, bool several = false) {
  if (several) {
    cmd->add_option("tir", a.tirs,
                    "Tyre property files (.tir: PAC2002, MF 5.2, 6.1, 6.2; .tire: the thesis "
                    "format), one or more")
        ->required()
        ->check(CLI::ExistingFile);
  } else {
    cmd->add_option(
           "tir", a.tir,
           "Tyre property file (.tir: PAC2002, MF 5.2, 6.1, 6.2; .tire: the thesis format)")
        ->required()
        ->check(CLI::ExistingFile);
  }
  cmd->add_option("--out,--output,-o", a.output, "Output CSV file (--output: the same)")
      ->required();
  cmd->add_flag("--turn-slip", a.turn_slip, "Evaluate the turn-slip (zeta) factors from phit");
  cmd->add_flag("--no-limits", a.no_limits,
                "Do not clamp inputs to the file's [*_RANGE] limits, no E <= 1, no "
                "low-speed model");
  cmd->add_flag("--strict", a.strict,
                "Refuse a .tir file that leaves out force or moment coefficients its FITTYP "
                "needs (exit 2); without it they are listed on stderr and defaulted");
  cmd->add_flag("--book-slip", a.book_slip,
                "Use alpha* = tan(alpha), gamma* = sin(gamma) (Pacejka 2012) instead of the "
                "angles (TNO)");
  cmd->add_option("--side", a.side,
                  "Side the tyre is mounted on: file (as fitted, default), left, right; the "
                  "other side than TYRESIDE is evaluated mirrored")
      ->check(CLI::IsMember({"file", "left", "right"}));
}

std::string fmt(double v) {
  if (v == 0.0) v = 0.0;  // no "-0" in the output
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void append_row(std::string& out, const double* inputs, const mf::MfOutput& r) {
  for (int i = 0; i < kNumInputs; ++i) {
    out += fmt(inputs[i]);
    out += ',';
  }
  double vals[mf::kMfOutputColumns];
  mf::output_values(r, vals);
  const int n = mf::kMfOutputColumns;
  for (int i = 0; i < n; ++i) {
    out += fmt(vals[i]);
    out += i + 1 < n ? ',' : '\n';
  }
}

std::string header_line() {
  std::string h;
  for (const char* c : mf::kMfGridColumnNames) {
    h += c;
    h += ',';
  }
  for (int k = 0; k < mf::kMfOutputColumns; ++k) {
    h += mf::kMfOutputColumnNames[k];
    h += k + 1 < mf::kMfOutputColumns ? ',' : '\n';
  }
  return h;
}

// Write-then-rename (terrain/text_io.h), into an output folder made if missing (as
// `run --out` does), so a failed command leaves no complete-looking output.
void write_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code mk;
  if (!parent.empty()) std::filesystem::create_directories(parent, mk);
  text::write_file_atomically(path, text);
}

// A non-finite result stops the command; the message names the row (where) and, from
// the stage values of the evaluation, the quantity and the inputs or coefficients that
// made it non-finite.
void check_finite(const mf::MfOutput& r, const std::string& where, const mf::MfModel& model,
                  const mf::MfInput& in, const mf::MfOptions& opt) {
  const char* names[] = {"Fx_N", "Fy_N", "Mx_Nm", "My_Nm", "Mz_Nm", "Re_m", "rho_m", "Rl_m"};
  const double vals[] = {r.Fx_N, r.Fy_N, r.Mx_Nm, r.My_Nm, r.Mz_Nm, r.Re_m, r.rho_m, r.Rl_m};
  for (int k = 0; k < 8; ++k) {
    if (std::isfinite(vals[k])) continue;
    throw std::runtime_error(where + ": non-finite result (" + names[k] + " = " + fmt(vals[k]) +
                             "): " + mf::explain_non_finite(model, in, opt));
  }
}

// Loads a property file and lists on stderr, once, the coefficients it leaves at their
// defaults (refused instead with --strict).
mf::MfPropertyFile load_reported(const std::string& path, bool strict) {
  mf::MfPropertyFile f = mf::load_property_file(path, strict);
  const std::string report = mf::defaulted_coefficients_report(f.params);
  if (!report.empty()) std::cerr << "beamtire: warning: " << report << "\n";
  return f;
}

int run_eval(const MfCommonArgs& a, const std::string& input) {
  const mf::MfPropertyFile file = load_reported(a.tir, a.strict);
  const mf::MfModel model(file.params);
  const mf::MfOptions opt = options_of(a);
  const mf::MfInputGrid g = mf::read_input_grid(input);
  std::string out = header_line();
  const std::size_t n = g.rows.size() / kNumInputs;
  std::vector<mf::MfInput> points(n);
  for (std::size_t i = 0; i < n; ++i) points[i] = g.input(i);
  const std::vector<mf::MfOutput> results = evaluate_points(model, file, points, opt);
  out.reserve(out.size() + n * 400);
  for (std::size_t i = 0; i < n; ++i) {
    check_finite(results[i], input + ": data row " + std::to_string(i + 1), model, points[i], opt);
    append_row(out, &g.rows[i * kNumInputs], results[i]);
  }
  write_atomically(a.output, out);
  std::cerr << "mf-eval: " << n << " points, " << file.format_name() << " (" << a.tir << ") -> "
            << a.output << "\n";
  return 0;
}

struct CurveArgs {
  std::vector<std::string> sweeps = {"alpha"};
  std::vector<double> pressures;
  std::vector<double> fz;
  double from = std::nan("");
  double to = std::nan("");
  int n = 101;
  // Fixed values of the slips that are not swept: one curve per combination.
  std::vector<double> kappas = {0.0};
  std::vector<double> alphas = {0.0};
  double gamma = 0.0, phit = 0.0, vx = 0.0;
};

struct FixedSlip {
  double kappa = 0.0, alpha = 0.0;
};

// The (kappa, alpha) pairs a sweep runs at: the listed values of the slips it does not
// sweep (a swept slip's fixed value plays no part).
std::vector<FixedSlip> fixed_slips(const std::string& sweep, const CurveArgs& c) {
  const std::vector<double> none = {0.0};
  const std::vector<double>& ks = sweep == "kappa" ? none : c.kappas;
  const std::vector<double>& as = sweep == "alpha" ? none : c.alphas;
  std::vector<FixedSlip> out;
  for (double k : ks) {
    for (double a : as) out.push_back({k, a});
  }
  return out;
}

// One curve: `which` (the input column) from lo to hi in c.n points at the fixed slips,
// load and pressure; rows with the mf-eval columns, then tyre and sweep.
void append_curve(const mf::MfModel& model, const mf::MfPropertyFile& file,
                  const mf::MfOptions& opt, const std::string& tyre, const std::string& sweep,
                  int which, double lo, double hi, const FixedSlip& fixed, double fz, double pr,
                  double vx, const CurveArgs& c, std::string& out) {
  std::vector<double> rows(static_cast<std::size_t>(c.n) * kNumInputs);
  std::vector<mf::MfInput> points(static_cast<std::size_t>(c.n));
  for (int i = 0; i < c.n; ++i) {
    double* v = &rows[static_cast<std::size_t>(i) * kNumInputs];
    const double init[kNumInputs] = {fz, fixed.kappa, fixed.alpha, c.gamma, c.phit, vx, pr, 0.0};
    std::copy(init, init + kNumInputs, v);
    v[which] = lo + (hi - lo) * i / (c.n - 1);
    points[static_cast<std::size_t>(i)] = mf::input_of_row(v);
  }
  const std::vector<mf::MfOutput> results = evaluate_points(model, file, points, opt);
  for (int i = 0; i < c.n; ++i) {
    const double* v = &rows[static_cast<std::size_t>(i) * kNumInputs];
    check_finite(results[static_cast<std::size_t>(i)],
                 "mf-curves: " + tyre + ": Fz " + fmt(fz) + ", kappa " + fmt(v[1]) + ", alpha " +
                     fmt(v[2]) + ", " + sweep + " swept",
                 model, points[static_cast<std::size_t>(i)], opt);
    append_row(out, v, results[static_cast<std::size_t>(i)]);
    out.back() = ',';
    out += tyre + "," + sweep + "\n";
  }
}

// One file's curves: for each pressure, each sweep, each fixed (kappa, alpha) and each
// load. Appends rows with
// the mf-eval columns and then tyre (file name without folder) and sweep.
std::size_t append_curves(const std::string& path, const MfCommonArgs& a, const CurveArgs& c,
                          std::string& out) {
  const mf::MfPropertyFile file = load_reported(path, a.strict);
  const mf::MfModel model(file.params);
  const mf::MfParams& p = model.params();
  const mf::MfOptions opt = options_of(a);
  const std::string tyre = std::filesystem::path(path).filename().string();
  // Default sweep ranges: the file's validity range where finite, else a classic span.
  auto pick = [](double v, double file_v, double def) {
    if (std::isfinite(v)) return v;
    return std::isfinite(file_v) ? file_v : def;
  };
  std::vector<double> loads = c.fz;
  if (loads.empty()) loads = {0.5 * p.FNOMIN, p.FNOMIN, 1.5 * p.FNOMIN};
  for (double fz : loads) {
    if (!(fz >= 0.0) || !std::isfinite(fz)) {
      throw std::runtime_error("mf-curves: --fz: loads must be finite and >= 0");
    }
  }
  for (const auto* list : {&c.kappas, &c.alphas}) {
    for (double x : *list) {
      if (!std::isfinite(x)) {
        throw std::runtime_error(std::string("mf-curves: ") +
                                 (list == &c.kappas ? "--kappa" : "--alpha") +
                                 ": values must be finite");
      }
    }
  }
  std::vector<double> pressures = c.pressures;
  if (pressures.empty()) pressures = {p.INFLPRES};  // written as the pressure used
  const double vx = c.vx != 0.0 ? c.vx : p.LONGVL;
  std::size_t curves = 0;
  for (double pr : pressures) {
    for (const std::string& sweep : c.sweeps) {
      double lo = 0.0, hi = 0.0;
      int which = 0;
      if (sweep == "kappa") {
        which = 1;
        lo = pick(c.from, p.KPUMIN, -1.0);
        hi = pick(c.to, p.KPUMAX, 1.0);
      } else if (sweep == "alpha") {
        which = 2;
        lo = pick(c.from, std::max(p.ALPMIN, -0.35), -0.35);
        hi = pick(c.to, std::min(p.ALPMAX, 0.35), 0.35);
      } else {
        which = 3;
        lo = pick(c.from, p.CAMMIN, -0.1);
        hi = pick(c.to, p.CAMMAX, 0.1);
      }
      if (!(hi > lo)) throw std::runtime_error("mf-curves: --to must be greater than --from");
      for (const FixedSlip& fixed : fixed_slips(sweep, c)) {
        for (double fz : loads) {
          ++curves;
          append_curve(model, file, opt, tyre, sweep, which, lo, hi, fixed, fz, pr, vx, c, out);
        }
      }
    }
  }
  return curves;
}

int run_curves(const MfCommonArgs& a, const CurveArgs& c) {
  std::string out = header_line();
  out.back() = ',';
  out += "tyre,sweep\n";
  std::size_t curves = 0;
  for (const std::string& path : a.tirs) curves += append_curves(path, a, c, out);
  write_atomically(a.output, out);
  std::cerr << "mf-curves: " << a.tirs.size() << " file(s), " << curves << " curves x " << c.n
            << " points -> " << a.output << "\n";
  return 0;
}

int guarded(const std::function<int()>& f) {
  try {
    return f();
  } catch (const mf::TirError& e) {
    std::cerr << "beamtire: error: " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "beamtire: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void register_mf_commands(CLI::App& app, int& exit_code) {
  {
    auto a = std::make_shared<MfCommonArgs>();
    auto input = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand(
        "mf-eval",
        "Steady-state Magic Formula, combined slip, one row per operating point.\n"
        "Input CSV columns (header required, any order): Fz_N, kappa, alpha_rad, gamma_rad,\n"
        "phit_1pm, Vx_mps, p_Pa (0 = file's INFLPRES), omega_radps (0 = estimate from Vx,\n"
        "kappa and Re). Output: the inputs, then Fx_N ... omega_radps_used (ISO-W, SI).\n"
        "Exit status: 0 done, 2 bad input (file, line and column or key named).");
    add_common(cmd, *a);
    cmd->add_option("--input,-i", *input, "Input grid CSV")->required()->check(CLI::ExistingFile);
    cmd->callback(
        [a, input, &exit_code]() { exit_code = guarded([&]() { return run_eval(*a, *input); }); });
  }
  {
    auto a = std::make_shared<MfCommonArgs>();
    auto c = std::make_shared<CurveArgs>();
    CLI::App* cmd = app.add_subcommand(
        "mf-curves",
        "Force/moment-slip curves of the steady-state Magic Formula (plot data) of one or\n"
        "more tyre files: for each file, pressure, swept input, fixed (kappa, alpha) pair\n"
        "and load one curve; the mf-eval columns, then tyre (file name) and sweep. Plots:\n"
        "scripts/plot_mf.py curves.");
    add_common(cmd, *a, true);
    cmd->add_option("--sweep", c->sweeps,
                    "Swept input(s): kappa, alpha (rad), gamma (rad); e.g. alpha,kappa")
        ->delimiter(',')
        ->check(CLI::IsMember({"kappa", "alpha", "gamma"}));
    cmd->add_option("--fz", c->fz, "Vertical loads in N (default 0.5, 1, 1.5 x FNOMIN)")
        ->delimiter(',');
    cmd->add_option("--from", c->from, "Sweep start (default: the file's range)");
    cmd->add_option("--to", c->to, "Sweep end (default: the file's range)");
    cmd->add_option("--points,-n", c->n, "Points per curve")->check(CLI::Range(2, 1000000));
    cmd->add_option("--kappa", c->kappas,
                    "Fixed kappa(s) when not swept, e.g. -0.1,0,0.1: one curve each")
        ->delimiter(',');
    cmd->add_option("--alpha", c->alphas,
                    "Fixed alpha(s) (rad) when not swept, e.g. 0,0.05,0.1: one curve each")
        ->delimiter(',');
    cmd->add_option("--gamma", c->gamma, "Fixed gamma (rad) when not swept");
    cmd->add_option("--phit", c->phit, "Turn slip (1/m), with --turn-slip");
    cmd->add_option("--vx", c->vx, "Speed (m/s; default: the file's LONGVL)");
    cmd->add_option("--pressure", c->pressures,
                    "Inflation pressure(s) in Pa, e.g. 180000,220000 (default: each file's "
                    "INFLPRES)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    cmd->callback(
        [a, c, &exit_code]() { exit_code = guarded([&]() { return run_curves(*a, *c); }); });
  }
  register_mf_fit_command(app, exit_code);
}

}  // namespace bt::engine

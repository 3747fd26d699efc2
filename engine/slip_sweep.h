// `beamtire slip-sweep SCENARIO.toml`: steady-state force-slip curves of a tyre at a
// fixed vertical load, for one or several friction laws, written as CSV.
//
// The scenario has [tyre], [ground], [friction] (the base settings; `law` is replaced
// by each entry of [slip_sweep] laws), [output] dir and:
//
// [slip_sweep]
//   laws = "kinematic,coulomb,stick_slip"   comma-separated friction laws
//   load_N = 3000.0            (N, > 0) vertical load: the hub height that carries it (static,
//                              frictionless evaluation) is held fixed during the sweep
//   speed_mps = 1.0            (m/s, > 0) hub speed along the road
//   kappa_min = -0.5, kappa_max = 0.5, kappa_points = 21
//                              longitudinal slip kappa = (omega r - V_x) / V_x with r
//                              the hub height (the loaded radius): omega = (1 + kappa) V / r;
//                              kappa_min, kappa_max in [-1, 10], points in [0, 100000]
//   alpha_max_deg = 10.0, alpha_points = 21
//                              (deg) slip angle from -max to +max at free rolling
//                              (kappa = 0): yaw = -alpha, tan(alpha) = V_sy / |V_x|;
//                              alpha_max_deg in [0, 45], points in [0, 100000]
//   camber_deg = 0.0           (deg, [-45, 45]) inclination during both sweeps
//   dt_s = 0.002               (s, [1e-6, 0.1]) step of the rolling between points
//   settle_m = 0.5             (m, > 0) distance rolled at each point before sampling (several
//                              patch lengths: the stick-slip law's patch needs it; the
//                              memoryless laws are steady after one step)
//   average_m = 0.1            (m, > 0, <= settle_m) the last stretch of it over which
//                              forces are averaged
//
// Output: OUT/slip_sweep.csv with one row per point:
//   sweep (kappa | alpha), law, kappa, alpha_deg, Fx_N, Fy_N, Fz_N, Mz_Nm (TYDEX W).
// Each law's sweep continues from the previous point (its stick state carries over), so
// points are visited in order from the most negative slip.
#pragma once

#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/scenario_reader.h"

namespace bt::engine {

struct SlipSweepOptions {
  std::string out_dir;         // "" -> [output] dir
  std::string scenario_dir;    // for relative paths in [tyre] / [ground]
  double max_memory_gb = 0.0;  // (GiB) --max-memory-gb; 0: the machine's physical memory
};

// Runs the sweep; returns the exit code (0 ok, 1 failed run, 2 bad input) and prints a
// summary or the error.
int run_slip_sweep(ScenarioDocument& doc, const SlipSweepOptions& opt, std::ostream& out,
                   std::ostream& err);

void register_slip_sweep_command(CLI::App& app, int& exit_code);

}  // namespace bt::engine

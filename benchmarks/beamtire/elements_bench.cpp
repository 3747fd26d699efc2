// The element-count benchmark: the thesis drop and pull scenarios (as examples/drop.toml
// and examples/pull.toml: plane ground, dt = 1 ms; the drop loaded, see drop_text) with one
// physical tyre (the thesis's 1080-element stiffnesses as distributed stiffnesses, tyre.stiffness =
// "distributed") at N = 240 (60 x 4) and 360 x 3 refined by 2 both ways up to 1,105,920 elements,
// on 1 and 2 threads. Each iteration runs `steps` steps of the engine's Simulation after a few
// warm-up steps (setup and warm-up excluded). scripts/bench-elements.sh runs it and writes
// benchmarks/results/elements.csv, elements.md and elements.png.
//
//   build/bin/bench_elements --benchmark_counters_tabular=true
//
// Counters: elements; contact (mean elements in contact); ms_per_step (wall);
// evals_per_step; ns_per_contact_eval (wall per evaluation / contact elements);
// rtf (simulated / wall seconds); rss_MB (peak resident memory of the process so far:
// the sizes run in ascending order, so it is this size's peak); ms_<stage> (the tyre's
// stage timers per step: rays, radial_solve, tangential_solve, friction_law, wrench,
// jacobian).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <sstream>
#include <string>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "engine/tyre_beam.h"

namespace {

struct Size {
  int n_circ, n_lat, steps;
};
// Fewer steps at the large sizes keep the whole program within a few minutes.
constexpr Size kSizes[] = {{60, 4, 400},   {360, 3, 400},  {720, 6, 200}, {1440, 12, 100},
                           {2880, 24, 40}, {5760, 48, 16}, {11520, 96, 8}};
constexpr int kWarmup = 3;

// The [tyre] and [ground] of both scenarios; the thesis geometry.
std::string tyre_text(const Size& s) {
  std::ostringstream t;
  t << "[tyre]\nmodel = \"beam\"\nn_circ = " << s.n_circ << "\nn_lat = " << s.n_lat
    << "\nunloaded_radius_m = 0.305\nrim_radius_m = 0.2\nwidth_m = 0.2\n"
       "stiffness = \"distributed\"\n\n[ground]\ntype = \"plane\"\nheight_m = 0.0\n";
  return t.str();
}

// examples/drop.toml's wheel (20 kg) with a 2.9 kN extra load (the pull's wheel load),
// settled on the ground and started downward at 0.3 m/s, so every measured step
// bounces in contact (the free drop would spend most steps in the air).
std::string drop_text(const Size& s) {
  return "[scenario]\nkind = \"drop\"\nduration_s = 10.0\ndt_s = 0.001\n"
         "[integrator]\nbeta = 0.3025\ngamma = 0.6\n"
         "[rig]\nmass_kg = 20.0\nspin_inertia_kgm2 = 1.0\nextra_load_N = 2900.0\n"
         "settle = true\n"
         "[rig.z]\nmotion = \"free\"\nvelocity_mps = -0.3\n" +
         tyre_text(s);
}

// examples/pull.toml: towed at 0.5 m/s at the thesis's loaded radius, spin free,
// kinematic friction law.
std::string pull_text(const Size& s) {
  return "[scenario]\nkind = \"pull\"\nduration_s = 10.0\ndt_s = 0.001\n"
         "[integrator]\nbeta = 0.25\ngamma = 0.5\n"
         "[rig]\nmass_kg = 25.0\nspin_inertia_kgm2 = 1.0\nsettle = false\n"
         "[rig.x]\nmotion = \"rate\"\nvelocity_mps = 0.5\n"
         "[rig.z]\nmotion = \"fixed\"\ninitial_m = 0.295\n"
         "[rig.phi]\nmotion = \"free\"\nrate_radps = 0.0\n" +
         tyre_text(s) +
         "[friction]\nlaw = \"kinematic\"\nmu = 0.4\nkappa_c = 0.25\n"
         "rolling_radius = \"fixed\"\nrolling_radius_m = 0.295\nslip_reg_speed_mps = 0.01\n";
}

double peak_rss_MB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_Elements(benchmark::State& state) {
  const bool pull = state.range(0) == 1;
  const Size& size = kSizes[state.range(1)];
  const int threads = static_cast<int>(state.range(2));
  const long n = static_cast<long>(size.n_circ) * size.n_lat;
  state.SetLabel(std::string(pull ? "pull" : "drop") + " N=" + std::to_string(n) +
                 " threads=" + std::to_string(threads));
  double wall_s = 0.0, sim_s = 0.0, contact = 0.0;
  long steps = 0, evals = 0;
  std::vector<std::pair<std::string, double>> stages;
  for (auto _ : state) {
    state.PauseTiming();
    bt::engine::ScenarioDocument doc = bt::engine::ScenarioDocument::from_string(
        pull ? pull_text(size) : drop_text(size), pull ? "pull" : "drop");
    bt::engine::Simulation sim(doc, bt::engine::SimulationOptions{threads, ""});
    const auto& beam = dynamic_cast<const bt::engine::BeamTyreModel&>(sim.tyre()).tyre();
    for (int k = 0; k < kWarmup; ++k) sim.step();
    const long evals0 = sim.counters().tyre_evaluations;
    const auto stages0 = sim.tyre_stage_seconds();
    const double t0_sim = sim.t();
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < size.steps; ++k) {
      sim.step();
      contact += beam.result().patch.n_contact;
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    sim_s += sim.t() - t0_sim;
    steps += size.steps;
    evals += sim.counters().tyre_evaluations - evals0;
    const auto stages1 = sim.tyre_stage_seconds();
    if (stages.empty()) {
      stages = stages1;
      for (auto& s : stages) s.second = 0.0;
    }
    for (std::size_t k = 0; k < stages.size(); ++k)
      stages[k].second += stages1[k].second - stages0[k].second;
    state.ResumeTiming();
  }
  const double st = static_cast<double>(steps);
  const double mean_contact = contact / st;
  state.counters["elements"] = static_cast<double>(n);
  state.counters["threads"] = threads;
  state.counters["contact"] = mean_contact;
  state.counters["ms_per_step"] = 1e3 * wall_s / st;
  state.counters["evals_per_step"] = static_cast<double>(evals) / st;
  state.counters["ns_per_contact_eval"] =
      mean_contact > 0.0 ? 1e9 * wall_s / static_cast<double>(evals) / mean_contact : 0.0;
  state.counters["rtf"] = sim_s / wall_s;
  state.counters["rss_MB"] = peak_rss_MB();
  for (const auto& [name, sec] : stages) state.counters["ms_" + name] = 1e3 * sec / st;
}

void args(benchmark::internal::Benchmark* b) {
  for (int k = 0; k < static_cast<int>(std::size(kSizes)); ++k)
    for (int scenario = 0; scenario < 2; ++scenario)
      for (int threads = 1; threads <= 2; ++threads) b->Args({scenario, k, threads});
  b->ArgNames({"pull", "size", "threads"});
  b->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
}
BENCHMARK(BM_Elements)->Apply(args);

}  // namespace

BENCHMARK_MAIN();

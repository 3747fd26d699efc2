// The beam tyre on deformable soil: examples/soil_pull.toml (1080 elements, dt = 1 ms,
// SCM default soil on 10 mm columns) per simulated second, and the cost of a step
// against the size of the soil already touched (a fresh track against one whose grid
// already holds a 1 km rut, 20 columns wide: the sparse grid's lookups must not grow
// with the track).
//
//   build/bin/bench_soil --benchmark_counters_tabular=true
//
// Counters: rtf_cpu = simulated seconds per CPU second of this process (the machines
// are shared: CPU time is the stable figure), us_per_step (CPU), evals_per_step,
// bytes_per_cell (soil state per touched column).
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <string>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"

namespace {

double cpu_s() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

void BM_SoilPull(benchmark::State& state) {
  const double track_m = static_cast<double>(state.range(0));
  state.SetLabel("soil_pull.toml, pre-touched track " + std::to_string(state.range(0)) + " m");
  double sim_s = 0.0, cpu = 0.0, bytes_per_cell = 0.0;
  long steps = 0, evals = 0;
  for (auto _ : state) {
    state.PauseTiming();
    bt::engine::ScenarioDocument doc = bt::engine::ScenarioDocument::from_file(
        (std::filesystem::path(BT_SOURCE_DIR) / "examples" / "soil_pull.toml").string());
    doc.apply_override("scenario.duration_s=0.3");
    bt::engine::Simulation sim(doc, bt::engine::SimulationOptions{1, ""});
    bt::terrain::SoilGrid& g = *sim.soil_for_benchmark();
    // A rut behind the start (x < -0.5 m), so it is in the grid but not under the wheel.
    const long n = static_cast<long>(track_m / g.cell_m());
    for (long ix = 0; ix < n; ++ix)
      for (long iy = -10; iy < 10; ++iy) g.touch(-50 - ix, iy).plastic_sinkage_m = 0.0f;
    const long evals0 = sim.counters().tyre_evaluations;
    state.ResumeTiming();
    const double c0 = cpu_s();
    while (!sim.done()) sim.step();
    cpu += cpu_s() - c0;
    sim_s += sim.t();
    steps += sim.step_index();
    evals += sim.counters().tyre_evaluations - evals0;
    bytes_per_cell = static_cast<double>(g.bytes()) / static_cast<double>(g.touched_cells());
  }
  state.counters["rtf_cpu"] = sim_s / cpu;
  state.counters["us_per_step"] = 1e6 * cpu / static_cast<double>(steps);
  state.counters["evals_per_step"] = static_cast<double>(evals) / static_cast<double>(steps);
  state.counters["bytes_per_cell"] = bytes_per_cell;
}

BENCHMARK(BM_SoilPull)->Arg(1)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

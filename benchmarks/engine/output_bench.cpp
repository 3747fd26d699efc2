// Cost of the per-element outputs.
//
//  BM_ElementCsvFormat / ...AndWrite   elements.csv rows of the whole net of a
//                                      1,105,920-element tyre (11520 x 96, the thesis's
//                                      stiffnesses as distributed values, 10 mm on a
//                                      plane): formatting only / formatted and written
//  BM_VtkTyreStep                      one OUT/vtk/tyre_NNNNNN.vtp of the same net
//                                      (field gathering + binary write), as a run does
//  BM_PullOutputShare/1, /2             examples/pull.toml (1080 elements, 1000 steps)
//                                      with elements.csv (/1 contact rows, /2 the whole
//                                      net) and VTK every 10th step against the same
//                                      run with hub.csv only
// Counters: B_per_elem = bytes per element-step; bytes_per_second = MB/s of the file
// format (CPU time); output_share = (cpu_with - cpu_without) / cpu_with, process CPU
// time of whole runs on one thread.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <time.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "engine/run.h"
#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "engine/vtk_series.h"

namespace {

namespace fs = std::filesystem;
using bt::engine::ScenarioDocument;
using bt::engine::Simulation;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("bt_output_bench_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The net held 10 mm into a plane (its initial evaluation is the state).
std::unique_ptr<Simulation> tyre_sim(int n_circ, int n_lat) {
  const std::string text = R"([scenario]
kind = "pull"
duration_s = 0.001
dt_s = 0.001
[rig]
settle = false
[rig.x]
motion = "fixed"
[rig.z]
motion = "fixed"
initial_m = 0.295
[rig.phi]
motion = "fixed"
[tyre]
model = "beam"
n_circ = )" + std::to_string(n_circ) +
                           "\nn_lat = " + std::to_string(n_lat) + R"(
unloaded_radius_m = 0.305
rim_radius_m = 0.2
width_m = 0.2
stiffness = "distributed"
)";
  ScenarioDocument doc = ScenarioDocument::from_string(text, "output_bench.toml");
  return std::make_unique<Simulation>(doc, bt::engine::SimulationOptions{1, ""});
}

Simulation& tyre_1p1m() {
  static std::unique_ptr<Simulation> sim = tyre_sim(11520, 96);
  return *sim;
}

void csv(benchmark::State& state, bool to_file) {
  Simulation& sim = tyre_1p1m();
  const bt::engine::ElementRows& rows = *sim.tyre().element_rows();
  const fs::path dir = scratch("csv");
  std::FILE* f = to_file ? std::fopen((dir / "elements.csv").c_str(), "wb") : nullptr;
  std::string buf;
  rows.append_csv_rows(buf, 0, 0.0, false);  // grow the buffer once, untimed
  long step = 0;
  double bytes = 0.0;
  for (auto _ : state) {
    buf.clear();
    rows.append_csv_rows(buf, step, 1e-3 * static_cast<double>(step), false);
    ++step;
    if (f) {
      std::fwrite(buf.data(), 1, buf.size(), f);
      std::fflush(f);
      std::rewind(f);  // one step's size on disk
    }
    bytes += static_cast<double>(buf.size());
    benchmark::DoNotOptimize(buf.data());
  }
  if (f) std::fclose(f);
  fs::remove_all(dir);
  const double n = 11520.0 * 96.0;
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["elements"] = n;
  state.counters["B_per_elem"] = bytes / static_cast<double>(state.iterations()) / n;
}
void BM_ElementCsvFormat(benchmark::State& s) {
  csv(s, false);
}
void BM_ElementCsvFormatAndWrite(benchmark::State& s) {
  csv(s, true);
}
BENCHMARK(BM_ElementCsvFormat)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ElementCsvFormatAndWrite)->Unit(benchmark::kMillisecond);

// Arg: elements (1080: the thesis net, 360 x 3; 1105920: 11520 x 96).
void BM_VtkTyreStep(benchmark::State& state) {
  std::unique_ptr<Simulation> small;
  if (state.range(0) == 1080) small = tyre_sim(360, 3);
  Simulation& sim = small ? *small : tyre_1p1m();
  const fs::path dir = scratch("vtk");
  bt::engine::VtkSeriesWriter w(dir.string(), sim);
  w.write_step(sim);  // buffers sized once, untimed
  const std::size_t before = w.tyre_bytes();
  for (auto _ : state) {
    w.write_step(sim);
    // The same step again next time: remove the files first, so each write creates
    // new files as in a run (replacing a file by rename costs ext4 a data flush).
    state.PauseTiming();
    for (const char* f : {"tyre_000000.vtp", "hub_000000.vtp"}) fs::remove(dir / "vtk" / f);
    state.ResumeTiming();
  }
  const double bytes = static_cast<double>(w.tyre_bytes() - before);
  fs::remove_all(dir);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["B_per_elem"] =
      bytes / static_cast<double>(state.iterations()) / static_cast<double>(state.range(0));
}
BENCHMARK(BM_VtkTyreStep)->Arg(1080)->Arg(1105920)->Unit(benchmark::kMillisecond);

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One pull run on one thread; returns its process CPU time (the VM is shared: wall
// time swings with the other users' load, CPU time much less).
double pull_run(int outputs, const fs::path& dir) {
  ScenarioDocument doc =
      ScenarioDocument::from_file((fs::path(BT_SOURCE_DIR) / "examples" / "pull.toml").string());
  if (outputs > 0) {
    for (const char* s : {"output.elements=true", "output.elements_every_n_steps=10",
                          "output.vtk=true", "output.vtk_every_n_steps=10"})
      doc.apply_override(s);
  }
  if (outputs > 1) doc.apply_override("output.elements_contact_only=false");
  bt::engine::RunOptions opt;
  opt.out_dir = dir.string();
  opt.threads = 1;
  std::ostringstream o, e;
  const double t0 = cpu_s();
  const bt::engine::RunResult r = bt::engine::run_scenario(doc, opt, o, e);
  const double t = cpu_s() - t0;
  if (r.exit_code != 0) throw std::runtime_error(e.str());
  return t;
}

// Arg 1: elements.csv (contact rows, the default) and VTK every 10th step; arg 2: the
// same with the whole net in elements.csv. Both against hub.csv alone.
void BM_PullOutputShare(benchmark::State& state) {
  const fs::path dir = scratch("pull");
  double with = 0.0, without = 0.0;
  long k = 0;
  for (auto _ : state) {
    // Fresh folders: removing an earlier run's files is not part of writing.
    const std::string n = std::to_string(k++);
    without += pull_run(0, dir / ("without" + n));
    with += pull_run(static_cast<int>(state.range(0)), dir / ("with" + n));
  }
  fs::remove_all(dir);
  const auto n = static_cast<double>(state.iterations());
  state.counters["cpu_with_s"] = with / n;
  state.counters["cpu_without_s"] = without / n;
  state.counters["output_share"] = (with - without) / with;
}
BENCHMARK(BM_PullOutputShare)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();

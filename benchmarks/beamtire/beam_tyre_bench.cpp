// Cost of one beam-tyre evaluation against net resolution, and the element-CSV writer.
//
// One physical tyre at every resolution: the thesis's 1080-element stiffnesses (360 x 3,
// r_ref 0.305 m, b 0.2 m) as distributed stiffnesses, refined by 2 in both directions
// per step (4x elements), 10 mm deflection on a rigid plane (about 3 kN). Counters:
//   contact     elements in contact
//   s_per_elem  evaluation time / elements of the net
//   s_per_cont  evaluation time / contact elements (the target: within 2x over the range)
//   B_per_elem  allocated state per element
//   rays, cols, sweeps  rays cast, columns in the radial solve, Gauss-Seidel sweeps
// Modes: static (the hub alternates by +-1 um so every evaluation re-solves, as in the
// rig's Newton iterations) and rolling (spin advances by 10 m/s x 1 ms per evaluation:
// the patch moves over the net).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "beamtire/element_csv.h"
#include "beamtire/lateral_modes.h"

namespace bt::beamtire {
namespace {

BeamTyreParams tyre_at(int nc, int nl) {
  BeamTyreParams ref;
  ref.n_circ = 360;
  ref.n_lat = 3;
  const DistributedStiffness d = to_distributed(ref.k, ref);
  BeamTyreParams p = ref;
  p.n_circ = nc;
  p.n_lat = nl;
  p.k = to_element(d, p);
  return p;
}

const contact::PlaneGround kLevel(Eigen::Vector3d::UnitZ(), 0.0);

void run(benchmark::State& state, bool rolling) {
  const int nc = static_cast<int>(state.range(0)), nl = static_cast<int>(state.range(1));
  BeamTyre tyre(tyre_at(nc, nl));
  RimPose pose;
  const double h = tyre.params().r_ref_m - 0.010;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, h);
  const double dphi = 10.0 * 1e-3 / (tyre.params().r_ref_m - 0.01);
  tyre.evaluate(pose, kLevel, 0.0);
  long k = 0;
  double contact = 0, rays = 0, cols = 0, sweeps = 0;
  for (auto _ : state) {
    if (rolling) {
      pose.phi_rad += dphi;
    } else {
      pose.p_W.z() = h + ((k & 1) ? 1e-6 : -1e-6);
    }
    ++k;
    const BeamResult& r = tyre.evaluate(pose, kLevel, 0.0);
    benchmark::DoNotOptimize(r.F_W.data());
    contact += r.patch.n_contact;
    rays += r.rays;
    cols += r.window_columns;
    sweeps += r.sweeps;
  }
  const double it = static_cast<double>(state.iterations());
  const double n = tyre.size();
  using C = benchmark::Counter;
  state.counters["elements"] = n;
  state.counters["contact"] = contact / it;
  state.counters["s_per_elem"] = C(n, C::kIsIterationInvariantRate | C::kInvert);
  state.counters["s_per_cont"] = C(contact / it, C::kIsIterationInvariantRate | C::kInvert);
  state.counters["B_per_elem"] = static_cast<double>(tyre.state_bytes()) / n;
  state.counters["rays"] = rays / it;
  state.counters["cols"] = cols / it;
  state.counters["sweeps"] = sweeps / it;
}

void BM_EvaluateStatic(benchmark::State& s) {
  run(s, false);
}
void BM_EvaluateRolling(benchmark::State& s) {
  run(s, true);
}

void resolutions(benchmark::internal::Benchmark* b) {
  b->Args({60, 4});  // 240 (the drop net, same physical tyre)
  for (int k = 0; k < 6; ++k) b->Args({360 << k, 3 << k});  // 1080 ... 1,105,920
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_EvaluateStatic)->Apply(resolutions);
BENCHMARK(BM_EvaluateRolling)->Apply(resolutions);

// The serial / parallel threshold of the net solve (BeamTyreParams::
// parallel_min_elements): one free run of L columns x N_l layers between two held
// columns (the halo of a patch), solved serially (parallel = 0) or by the parallel
// free-run solve (parallel = 1) on `threads` threads. Counter run_elem = L N_l. The
// threshold is the run size above which parallel on 2 threads beats serial.
//   OMP_WAIT_POLICY=passive build/bin/bench_beamtire --benchmark_filter=FreeRun
void BM_FreeRun(benchmark::State& state) {
  const int L = static_cast<int>(state.range(0)), nl = static_cast<int>(state.range(1));
  const bool parallel = state.range(2) != 0;
  const int threads = static_cast<int>(state.range(3));
  omp_set_num_threads(threads);
  const int nc = L + 8;
  TreadNet net(nc, nl);
  net.set_parallel_min_elements(parallel ? 0 : (1L << 62));
  const DirectionStiffness s{100.0, 100.0, 5.0};  // soft: a long-range halo
  const auto n = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nl);
  std::vector<NodeType> type(n, NodeType::free);
  std::vector<std::uint8_t> active(n, 0);
  std::vector<double> value(n, 0.0), u(n, 0.0), f(n, 0.0);
  for (int j = 0; j < nl; ++j) {  // held columns 0 and L + 1
    type[static_cast<std::size_t>(j)] = type[static_cast<std::size_t>((L + 1) * nl + j)] =
        NodeType::fixed;
    value[static_cast<std::size_t>(j)] = 1e-3;
    value[static_cast<std::size_t>((L + 1) * nl + j)] = 1e-3 * (1.0 + j);
  }
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> all;
  for (int i = 0; i <= L + 1; ++i) all.push_back(i);
  w.build(all, 0);
  const NodeSpec spec{type.data(), value.data(), nullptr, active.data()};
  for (auto _ : state) {
    std::fill(u.begin(), u.end(), 0.0);  // cold start: two sweeps, one run each
    const SolveStats st = net.solve(s, w, spec, u.data(), f.data(), 1e-13, 100);
    benchmark::DoNotOptimize(st.sweeps);
  }
  state.counters["run_elem"] = static_cast<double>(L) * nl;
  state.SetLabel(std::string(parallel ? "parallel" : "serial") +
                 " threads=" + std::to_string(threads));
  omp_set_num_threads(1);
}
void free_run_args(benchmark::internal::Benchmark* b) {
  for (int nl : {12, 24, 48, 96})
    for (int L : {32, 128, 512})
      for (int parallel = 0; parallel < 2; ++parallel) b->Args({L, nl, parallel, 2});
  b->Unit(benchmark::kMicrosecond)->UseRealTime();
}
BENCHMARK(BM_FreeRun)->Apply(free_run_args);

// The lateral transform of one column (to_modes then from_modes, the work of a free
// run per column) with the dense table (method 0) or FFTW's DCTs (method 1), for N_l
// layers: where FFTW overtakes the dense table sets LateralModes::kFftwMinLayers.
//   build/bin/bench_beamtire --benchmark_filter=LateralModes
void BM_LateralModes(benchmark::State& state) {
  const int nl = static_cast<int>(state.range(0));
  const auto method =
      state.range(1) == 0 ? LateralModes::Method::dense : LateralModes::Method::fftw;
  const LateralModes modes(nl, method);
  std::vector<double> r(static_cast<std::size_t>(nl)), a(r.size()), v(r.size());
  for (int j = 0; j < nl; ++j) r[static_cast<std::size_t>(j)] = std::sin(0.37 * j) + 0.1;
  for (auto _ : state) {
    modes.to_modes(r.data(), a.data());
    modes.from_modes(a.data(), v.data());
    benchmark::DoNotOptimize(v.data());
  }
  state.SetLabel(method == LateralModes::Method::dense ? "dense" : "fftw");
}
void lateral_mode_args(benchmark::internal::Benchmark* b) {
  for (int nl : {8, 16, 24, 32, 48, 64, 96, 128, 256, 1024})
    for (int method = 0; method < 2; ++method) b->Args({nl, method});
  b->Unit(benchmark::kNanosecond);
}
BENCHMARK(BM_LateralModes)->Apply(lateral_mode_args);

// Element CSV: all rows of a ~100k-element net (1040 x 96) per iteration.
void csv(benchmark::State& state, bool to_file) {
  BeamTyre tyre(tyre_at(1040, 96));
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, tyre.params().r_ref_m - 0.010);
  tyre.evaluate(pose, kLevel, 0.0);
  std::string buf;
  buf.reserve(16u << 20);
  const std::string path = "/tmp/bt_bench_elements.csv";
  std::FILE* f = to_file ? std::fopen(path.c_str(), "wb") : nullptr;
  long bytes = 0, step = 0;
  for (auto _ : state) {
    buf.clear();
    append_element_rows(tyre, buf, step, 1e-3 * static_cast<double>(step), false);
    ++step;
    if (f) {
      std::fwrite(buf.data(), 1, buf.size(), f);
      if (step % 16 == 0) std::rewind(f);  // keep the file small
    }
    bytes += static_cast<long>(buf.size());
    benchmark::DoNotOptimize(buf.data());
  }
  if (f) {
    std::fclose(f);
    std::remove(path.c_str());
  }
  state.SetBytesProcessed(bytes);
  state.counters["rows"] = tyre.size();
  state.counters["B_per_row"] =
      static_cast<double>(bytes) / static_cast<double>(state.iterations()) / tyre.size();
}
void BM_ElementCsvFormat(benchmark::State& s) {
  csv(s, false);
}
void BM_ElementCsvFormatAndWrite(benchmark::State& s) {
  csv(s, true);
}
BENCHMARK(BM_ElementCsvFormat)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ElementCsvFormatAndWrite)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bt::beamtire

BENCHMARK_MAIN();

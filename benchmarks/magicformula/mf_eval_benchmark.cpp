// Full steady-state combined-slip evaluations (Fx, Fy, Mx, My, Mz, radii, patch,
// stiffnesses) per second on one core, over a grid of operating points that covers
// load, slip, slip angle and camber (so no branch is always taken), one point at a
// time (MfModel::evaluate) and in blocks (MfModel::evaluate_batch, what mf-eval and
// mf-curves use). Target: >= 2 M/s per core for MF 6.1 and 6.2.
// Run on one core: taskset -c 1 build/bin/mf_eval_benchmark
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"

namespace {

std::vector<bt::mf::MfInput> grid(const bt::mf::MfParams& p) {
  std::vector<bt::mf::MfInput> v;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 16; ++j) {
      for (int k = 0; k < 8; ++k) {
        for (int g = 0; g < 2; ++g) {
          bt::mf::MfInput in;
          in.Fz_N = p.FNOMIN * (0.4 + 0.4 * i);
          in.kappa = -0.3 + 0.04 * j;
          in.alpha_rad = -0.2 + 0.05 * k;
          in.gamma_rad = 0.03 * g;
          in.Vx_mps = 20.0;
          v.push_back(in);
        }
      }
    }
  }
  return v;
}

void BM_MfEvaluate(benchmark::State& state, const std::string& file, bool turn_slip,
                   bool forces_only = false) {
  const bt::mf::MfModel m(bt::mf::load_tir(std::string(BT_SOURCE_DIR) + "/examples/tir/" + file));
  const std::vector<bt::mf::MfInput> pts = grid(m.params());
  bt::mf::MfOptions opt;
  opt.turn_slip = turn_slip;
  double sink = 0.0;
  for (auto _ : state) {
    for (const auto& in : pts) {
      const bt::mf::MfOutput o = forces_only ? m.evaluate_forces(in, opt) : m.evaluate(in, opt);
      sink += o.Fx_N + o.Fy_N + o.Mz_Nm + o.Mx_Nm + o.My_Nm;
    }
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}

// The same grid through the batch path.
void BM_MfEvaluateBatch(benchmark::State& state, const std::string& file, bool turn_slip) {
  const bt::mf::MfModel m(bt::mf::load_tir(std::string(BT_SOURCE_DIR) + "/examples/tir/" + file));
  const std::vector<bt::mf::MfInput> pts = grid(m.params());
  std::vector<bt::mf::MfOutput> out(pts.size());
  bt::mf::MfOptions opt;
  opt.turn_slip = turn_slip;
  double sink = 0.0;
  for (auto _ : state) {
    m.evaluate_batch(pts.data(), pts.size(), out.data(), opt);
    for (const auto& o : out) sink += o.Fx_N + o.Fy_N + o.Mz_Nm + o.Mx_Nm + o.My_Nm;
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}

BENCHMARK_CAPTURE(BM_MfEvaluate, mf61, std::string("MagicFormula61_Parameters.tir"), false);
BENCHMARK_CAPTURE(BM_MfEvaluate, mf62, std::string("MagicFormula62_Parameters.tir"), false);
BENCHMARK_CAPTURE(BM_MfEvaluate, mf52, std::string("MagicFormula52_Parameters.tir"), false);
// Forces and moments only (no deflection / loaded radius / contact patch): the rig's
// per-step call.
BENCHMARK_CAPTURE(BM_MfEvaluate, mf61_forces, std::string("MagicFormula61_Parameters.tir"), false,
                  true);
BENCHMARK_CAPTURE(BM_MfEvaluate, mf62_forces, std::string("MagicFormula62_Parameters.tir"), false,
                  true);
BENCHMARK_CAPTURE(BM_MfEvaluate, mf61_turn_slip, std::string("MagicFormula61_Parameters.tir"),
                  true);
BENCHMARK_CAPTURE(BM_MfEvaluateBatch, mf61, std::string("MagicFormula61_Parameters.tir"), false);
BENCHMARK_CAPTURE(BM_MfEvaluateBatch, mf62, std::string("MagicFormula62_Parameters.tir"), false);
BENCHMARK_CAPTURE(BM_MfEvaluateBatch, mf52, std::string("MagicFormula52_Parameters.tir"), false);
BENCHMARK_CAPTURE(BM_MfEvaluateBatch, mf61_turn_slip, std::string("MagicFormula61_Parameters.tir"),
                  true);

}  // namespace

BENCHMARK_MAIN();

// TeimOrbit .tir property files as every command loads them (mf_tir_reader: text,
// sections, coefficients, version checks), then the model built and evaluated at its
// nominal load with some slip.
#include <cmath>
#include <exception>

#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    const bt::mf::TirDocument doc =
        bt::mf::parse_tir_text(bt::fuzz::as_text(data, size), "fuzz.tir");
    const bt::mf::MfParams p = bt::mf::params_from_tir(doc);
    const bt::mf::MfModel model(p);
    bt::mf::MfInput in;
    in.Fz_N = std::isfinite(p.FNOMIN) && p.FNOMIN > 0.0 ? p.FNOMIN : 4000.0;
    in.kappa = 0.05;
    in.alpha_rad = 0.05;
    in.gamma_rad = 0.01;
    in.Vx_mps = std::isfinite(p.LONGVL) ? p.LONGVL : 16.7;
    (void)model.evaluate(in);
  } catch (const std::exception&) {
  }
  return 0;
}

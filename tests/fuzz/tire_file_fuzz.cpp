// The thesis's .tire property files (2006 coefficient names), loaded and the model
// built and evaluated at its nominal load with some slip.
#include <cmath>
#include <exception>

#include "magicformula/mf_model.h"
#include "magicformula/pacejka2006_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    const bt::mf::Pacejka2006File f =
        bt::mf::parse_pacejka2006_text(bt::fuzz::as_text(data, size), "fuzz.tire");
    const bt::mf::MfModel model(f.params);
    bt::mf::MfInput in;
    in.Fz_N = std::isfinite(f.params.FNOMIN) && f.params.FNOMIN > 0.0 ? f.params.FNOMIN : 4000.0;
    in.kappa = 0.05;
    in.alpha_rad = 0.05;
    in.Vx_mps = 16.7;
    (void)model.evaluate(in);
  } catch (const std::exception&) {
  }
  return 0;
}

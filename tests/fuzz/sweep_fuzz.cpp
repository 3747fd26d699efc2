// Sweep files of `beamtire sweep`: read and checked, then (for up to 16 cases) every
// case built against its base scenario as the sweep does before running anything. The
// file sits in a folder that links to every example, so `base = "pull.toml"` and
// `cases = "sweep_cases.csv"` resolve.
#include <exception>
#include <filesystem>

#include "engine/sweep_file.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

std::string sweep_folder() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(bt::fuzz::scratch_dir()) / "sweep";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(bt::fuzz::examples_dir())) {
    std::error_code ec;
    fs::create_symlink(e.path(), dir / e.path().filename(), ec);
  }
  return dir.string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  static const std::string dir = sweep_folder();
  const std::string path =
      bt::fuzz::write_scratch("sweep/fuzz_sweep.toml", bt::fuzz::as_text(data, size));
  try {
    const bt::engine::SweepSpec spec = bt::engine::read_sweep_file(path);
    if (spec.cases.size() > 16) return 0;  // building 1000s of cases only costs time
    const bt::engine::ScenarioDocument base = bt::engine::sweep_base_document(spec, {});
    bt::engine::check_sweep_cases(base, spec);
  } catch (const std::exception&) {
  }
  return 0;
}

// ESRI ASCII heightfields (.asc): loaded, then heights and normals queried at the
// centre and outside the grid as the heightfield ground does.
#include "terrain/grid_io.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/grid_queries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    bt::fuzz::exercise_grid(
        bt::terrain::parse_esri_ascii(bt::fuzz::as_text(data, size), "fuzz.asc"));
  } catch (const std::exception&) {
  }
  return 0;
}

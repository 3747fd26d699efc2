// STL ground meshes (ASCII and binary): loaded, put into an FCL scene and one ray cast.
#include "contact/mesh_io.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/mesh_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    bt::fuzz::exercise_mesh(bt::contact::parse_stl(bt::fuzz::as_text(data, size), "fuzz.stl"));
  } catch (const std::exception&) {
  }
  return 0;
}

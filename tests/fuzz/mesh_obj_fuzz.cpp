// Wavefront OBJ ground meshes: loaded, then put into an FCL scene as a [[ground.shape]]
// type = "mesh" is, and one ray cast down through its bounding box.
#include "contact/mesh_io.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/mesh_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    bt::fuzz::exercise_mesh(bt::contact::parse_obj(bt::fuzz::as_text(data, size), "fuzz.obj"));
  } catch (const std::exception&) {
  }
  return 0;
}

// The VTK writer's display-mesh path (ground.vtp, and soil_NNNNNN.vtp for a ground
// whose surface changes) with per-vertex point fields. With BT_VTK_TEST_OUT set, the
// file is left there for tests/engine/vtk_series_test.py to read with VTK's reader.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "contact/display_mesh.h"
#include "engine/vtk_series.h"
#include "terrain/height_grid.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

TEST(VtkWriter, DisplayMeshWithPointFields) {
  // A 5 x 4 node grid, heights h = 0.01 i - 0.02 j (m), and a "sinkage" of -h.
  std::vector<double> h;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i) h.push_back(0.01 * i - 0.02 * j);
  const terrain::HeightGrid grid(5, 4, -0.2, -0.1, 0.1, 0.05, h);
  contact::Aabb all;
  all.lo_W = Eigen::Vector3d(-10, -10, -10);
  all.hi_W = Eigen::Vector3d(10, 10, 10);
  contact::DisplayMesh m;
  contact::append_grid_surface(grid, all, 0, m);
  ASSERT_EQ(m.vertices_m.size(), 20u);
  ASSERT_EQ(m.triangles.size(), 24u);
  std::vector<float> sinkage;
  for (const Eigen::Vector3d& v : m.vertices_m) sinkage.push_back(static_cast<float>(-v.z()));
  m.point_fields.emplace_back("sinkage_m", sinkage);

  const char* keep = std::getenv("BT_VTK_TEST_OUT");
  const fs::path dir =
      keep != nullptr ? fs::path(keep)
                      : fs::temp_directory_path() / ("bt_vtk_writer_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "soil_surface.vtp";
  const std::size_t bytes = write_display_mesh(file.string(), m);
  EXPECT_EQ(bytes, fs::file_size(file));
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  EXPECT_NE(s.find("NumberOfPoints=\"20\""), std::string::npos);
  EXPECT_NE(s.find("NumberOfPolys=\"24\""), std::string::npos);
  EXPECT_NE(s.find("Name=\"sinkage_m\""), std::string::npos);
  EXPECT_NE(s.find("<AppendedData encoding=\"raw\">"), std::string::npos);

  // A field of the wrong length is refused, naming the file and the field.
  m.point_fields[0].second.pop_back();
  try {
    write_display_mesh((dir / "bad.vtp").string(), m);
    ADD_FAILURE() << "no error for a short point field";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sinkage_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.vtp"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "bad.vtp"));
  if (keep == nullptr) fs::remove_all(dir);
}

}  // namespace
}  // namespace bt::engine

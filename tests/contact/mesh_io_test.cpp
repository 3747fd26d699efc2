// OBJ and STL readers: geometry read back, and every malformed input refused with
// file and line (or facet) in the message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "contact/mesh_io.h"
#include "contact_test_util.h"

namespace bt::contact {
namespace {

using testing_util::write_file;

template <class F>
void expect_error(F&& load, const std::vector<std::string>& needles) {
  try {
    load();
    FAIL() << "no error";
  } catch (const MeshFormatError& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

double volume(const TriangleMesh& m) {  // divergence theorem; > 0 for outward triangles
  double v = 0.0;
  for (const auto& t : m.triangles) {
    v += m.vertices_m[t[0]].dot(m.vertices_m[t[1]].cross(m.vertices_m[t[2]])) / 6.0;
  }
  return v;
}

const char* kCubeObj =
    "# unit cube, quads\no cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvn 0 0 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2//1 3//1 7//1 6//1\nf 3/1/1 4/1/1 8/1/1 7/1/1\n"
    "f -8 -4 -1 -5\n";

TEST(MeshIo, ObjCubeIsClosedAndOutward) {
  const TriangleMesh m = load_obj(write_file("cube.obj", kCubeObj));
  EXPECT_EQ(m.vertices_m.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(volume(m), 1.0, 1e-15);
}

TEST(MeshIo, BoxMeshHasTheBoxVolume) {
  EXPECT_NEAR(volume(box_mesh({1.0, 2.0, 3.0})), 6.0, 1e-14);
}

TEST(MeshIo, ObjErrors) {
  const std::string a = write_file("short.obj", "v 0 0 0\nv 1 0\n");
  expect_error([&] { load_obj(a); }, {a + ":2", "3 coordinates"});
  const std::string b = write_file("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  expect_error([&] { load_obj(b); }, {b + ":4", "out of range"});
  const std::string c = write_file("word.obj", "v 0 0 0\nhello world\n");
  expect_error([&] { load_obj(c); }, {c + ":2", "unknown OBJ statement"});
  const std::string d = write_file("nan.obj", "v 0 nan 0\n");
  expect_error([&] { load_obj(d); }, {d + ":1", "finite"});
  expect_error([&] { parse_obj("v 0 0 0\nv 1e160 0 0\n", "far.obj"); },
               {"far.obj:2", "'1e160' is not a finite number within 1e9 m"});
  const std::string e = write_file("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expect_error([&] { load_obj(e); }, {e, "no triangles"});
  const std::string f = write_file("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  expect_error([&] { load_obj(f); }, {f + ":4", "non-zero integer"});
  expect_error([&] { load_mesh("/nonexistent/a.ply"); }, {"unknown mesh format"});
}

std::string ascii_tetra(bool flip_order) {
  // Tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1); normals correct, vertex order
  // optionally wrong on one facet.
  std::string s = "solid tet\n";
  auto facet = [&s](const char* n, const char* a, const char* b, const char* c) {
    s += std::string("facet normal ") + n + "\n outer loop\n  vertex " + a + "\n  vertex " + b +
         "\n  vertex " + c + "\n endloop\nendfacet\n";
  };
  facet("0 0 -1", "0 0 0", "0 1 0", "1 0 0");
  facet("0 -1 0", "0 0 0", "1 0 0", "0 0 1");
  facet("-1 0 0", "0 0 0", "0 0 1", "0 1 0");
  if (flip_order) {
    facet("1 1 1", "1 0 0", "0 0 1", "0 1 0");
  } else {
    facet("1 1 1", "1 0 0", "0 1 0", "0 0 1");
  }
  return s + "endsolid tet\n";
}

// A polygon fan over six vertices repeated 20000 times, plus zero-area faces: 140000
// triangles in the file, 4 distinct ones. The loader keeps the 4 and counts the rest.
TEST(MeshIo, DegenerateAndDuplicateTrianglesAreDroppedAndCounted) {
  // A hexagon (counter-clockwise from above), 7 on edge 1-2, 8 a copy of 1.
  std::string obj =
      "v 2 0 0\nv 1 2 0\nv -1 2 0\nv -2 0 0\nv -1 -2 0\nv 1 -2 0\nv 1.5 1 0\nv 2 0 0\n";
  for (int k = 0; k < 20000; ++k) obj += "f 1 2 3 4 5 6\nf 1 2 2\nf 1 7 2\nf 8 3 4\n";
  const TriangleMesh m = parse_obj(obj, "fan.obj");
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.vertices_m.size(), 7u) << "vertex 8 is vertex 1";
  EXPECT_EQ(m.degenerate_dropped, 40000u);               // f 1 2 2, f 1 7 2
  EXPECT_EQ(m.duplicate_dropped, 4u * 19999u + 20000u);  // the fans again, f 8 3 4
  double area = 0.0;  // the hexagon's: 12 m^2, every kept triangle facing up
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n =
        (m.vertices_m[t[1]] - m.vertices_m[t[0]]).cross(m.vertices_m[t[2]] - m.vertices_m[t[0]]);
    EXPECT_GT(n.z(), 0.0);
    area += 0.5 * n.norm();
  }
  EXPECT_DOUBLE_EQ(area, 12.0);
  const std::string all_flat = "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n";
  expect_error(
      [&] { parse_obj(all_flat, "flat.obj"); },
      {"flat.obj: mesh has no triangles of non-zero area", "all 2 triangles", "(lines 4-5)"});
  expect_error([&] { parse_obj("v 0 0 0\n", "none.obj"); }, {"none.obj", "no face statements"});
}

TEST(MeshIo, AsciiStlMergesVerticesAndFixesOrder) {
  for (bool flip : {false, true}) {
    const TriangleMesh m = load_stl(write_file("tet.stl", ascii_tetra(flip)));
    EXPECT_EQ(m.vertices_m.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 4u);
    EXPECT_NEAR(volume(m), 1.0 / 6.0, 1e-15) << "flip " << flip;
  }
}

std::string binary_stl(const TriangleMesh& m, bool poison) {
  std::string s(80, ' ');
  const auto n = static_cast<std::uint32_t>(m.triangles.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (std::size_t k = 0; k < m.triangles.size(); ++k) {
    float f[12] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a)
        f[3 + 3 * c + a] = static_cast<float>(m.vertices_m[m.triangles[k][c]][a]);
    if (poison && k == 5) f[4] = std::nanf("");
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    s.append(2, '\0');
  }
  return s;
}

TEST(MeshIo, BinaryStlRoundTrip) {
  const TriangleMesh box = box_mesh({0.5, 0.25, 2.0});
  const TriangleMesh m = load_stl(write_file("box.stl", binary_stl(box, false)));
  EXPECT_EQ(m.vertices_m.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(volume(m), 0.25, 1e-7);
  const std::string bad = write_file("nan.stl", binary_stl(box, true));
  expect_error([&] { load_stl(bad); }, {bad, "facet 5", "non-finite"});
}

TEST(MeshIo, StlErrors) {
  std::string t = ascii_tetra(false);
  const std::string a = write_file("cut.stl", t.substr(0, t.find("endsolid")));
  expect_error([&] { load_stl(a); }, {a, "missing 'endsolid'"});
  std::string quad = t;
  quad.replace(quad.find(" endloop"), 8, "  vertex 1 1 1\n endloop");
  const std::string b = write_file("quad.stl", quad);
  expect_error([&] { load_stl(b); }, {b + ":7", "endloop"});
  std::string word = t;
  word.replace(word.find("vertex 1 0 0"), 12, "vertex 1 x 0");
  const std::string c = write_file("word.stl", word);
  expect_error([&] { load_stl(c); }, {c + ":", "'x' is not a finite number"});
  const std::string d = write_file("junk.stl", "this is not an stl file");
  expect_error([&] { load_stl(d); }, {d, "neither ASCII STL"});
}

}  // namespace
}  // namespace bt::contact

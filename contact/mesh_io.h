// Triangle meshes for ground geometry, read from Wavefront OBJ and STL (ASCII and
// binary). Plain data, no FCL: contact/scene_ground.cpp turns them into BVH models.
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace bt::contact {

class MeshFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Vertices and counter-clockwise (seen from outside) triangles. For a closed mesh the
// triangle normals (v1 - v0) x (v2 - v0) point out of the solid.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<std::array<int, 3>> triangles;
  // What a file loader dropped (zero for meshes built in code).
  std::size_t degenerate_dropped = 0;  // zero-area, sliver or repeated-vertex triangles
  std::size_t duplicate_dropped = 0;   // the same three vertices as an earlier triangle
};

// OBJ: `v x y z [w]` and `f a b c ...` (1-based or negative indices, `a/t/n` forms;
// polygons are fan-triangulated); vn, vt, vp, o, g, s, l, p, usemtl, mtllib are
// ignored; any other statement, a short vertex, a bad or out-of-range index is an
// error naming file and line. Bit-identical vertices are merged; degenerate triangles
// (a repeated vertex, or area below 1e-12 of the longest edge squared) and duplicates
// (the same three vertices as an earlier one, any order) are dropped and counted in
// the mesh; no triangles left is an error.
TriangleMesh load_obj(const std::string& path);
// The same from the file's text; file_name stands in for the path in errors.
TriangleMesh parse_obj(const std::string& file_text, const std::string& file_name);

// STL: binary if the file size equals 84 + 50 n for the count n in its header, else
// ASCII (`solid ... facet normal ... outer loop vertex x3 endloop endfacet ...
// endsolid`). Identical vertices are merged, degenerate and duplicate facets dropped
// and counted as for OBJ. A facet whose stored normal disagrees with its vertex order
// is flipped to match the normal (some exporters get the order wrong). Errors name
// file and line (ASCII) or facet index (binary).
TriangleMesh load_stl(const std::string& path);
TriangleMesh parse_stl(const std::string& file_bytes, const std::string& file_name);

// By extension (.obj, .stl, case-insensitive); anything else is an error.
TriangleMesh load_mesh(const std::string& path);

// The mesh with its vertices scaled about the origin.
TriangleMesh scaled(TriangleMesh mesh, double scale);

// A closed box mesh of full side lengths size_m centred at the origin (12 triangles).
TriangleMesh box_mesh(const Eigen::Vector3d& size_m);

}  // namespace bt::contact

#include "contact/mesh_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string_view>

#include "terrain/height_grid.h"
#include "terrain/text_io.h"

namespace bt::contact {
namespace {

using text::lower;
using text::split_ws;

[[noreturn]] void fail(const std::string& path, long line, const std::string& what) {
  text::fail_at<MeshFormatError>(path, line, what);
}

// A coordinate of OBJ and STL files: a number within terrain::kMaxCoordinate_m.
bool parse_coordinate(const std::string& tok, double& v) {
  return text::parse_double(tok, v) && std::abs(v) <= terrain::kMaxCoordinate_m;
}

// Collects a mesh: merges bit-identical vertices and drops degenerate triangles (two
// corners at one point, or an area below 1e-12 of the longest edge squared: slivers
// give ray tests no stable answer) and repeated ones (the same three vertices as an
// earlier triangle, in any order). A polygon fan over a few vertices can otherwise
// put ~1e5 useless triangles into the BVH and every ray query.
struct MeshBuilder {
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> vertex_index;
  std::set<std::array<int, 3>> triangle_keys;
  std::size_t faces_read = 0;
  long first_line = 0, last_line = 0;  // of the face statements (text formats)

  void at_line(long line) {
    if (first_line == 0) first_line = line;
    last_line = line;
  }

  int add_vertex(const Eigen::Vector3d& p) {
    // + 0.0 makes -0 and +0 one key.
    const std::array<double, 3> key{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    auto [it, fresh] = vertex_index.try_emplace(key, static_cast<int>(mesh.vertices_m.size()));
    if (fresh) mesh.vertices_m.push_back(p);
    return it->second;
  }

  void add_triangle(const std::array<int, 3>& t) {
    ++faces_read;
    const auto& v = mesh.vertices_m;
    const Eigen::Vector3d& a = v[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = v[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = v[static_cast<std::size_t>(t[2])];
    const double edge2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
        !((b - a).cross(c - a).norm() > 1e-12 * edge2)) {
      ++mesh.degenerate_dropped;
      return;
    }
    std::array<int, 3> key = t;
    std::sort(key.begin(), key.end());
    if (!triangle_keys.insert(key).second) {
      ++mesh.duplicate_dropped;
      return;
    }
    mesh.triangles.push_back(t);
  }

  // what: "face statements" (OBJ) or "facets" (STL).
  TriangleMesh finish(const std::string& path, const char* what) {
    if (mesh.triangles.empty()) {
      fail(path, 0,
           faces_read == 0 ? std::string("mesh has no triangles (no ") + what + " in the file)"
                           : "mesh has no triangles of non-zero area: all " +
                                 std::to_string(faces_read) + " triangles read from its " + what +
                                 (first_line > 0 ? " (lines " + std::to_string(first_line) + "-" +
                                                       std::to_string(last_line) + ")"
                                                 : std::string()) +
                                 " are degenerate (zero area or a repeated vertex)");
    }
    return std::move(mesh);
  }
};

// A facet whose stored normal disagrees with its vertex order is flipped to match.
void add_facet(MeshBuilder& b, const Eigen::Vector3d& n, const Eigen::Vector3d (&v)[3]) {
  std::array<int, 3> t{b.add_vertex(v[0]), b.add_vertex(v[1]), b.add_vertex(v[2])};
  const Eigen::Vector3d vn = (v[1] - v[0]).cross(v[2] - v[0]);
  if (n.squaredNorm() > 0.0 && vn.dot(n) < 0.0) std::swap(t[1], t[2]);
  b.add_triangle(t);
}

TriangleMesh parse_stl_binary(const std::string& path, const std::string& data) {
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  MeshBuilder b;
  for (std::uint32_t k = 0; k < n; ++k) {
    float f[12];
    std::memcpy(f, data.data() + 84 + 50 * static_cast<std::size_t>(k), sizeof f);
    for (float x : f) {
      if (!(std::abs(x) <= terrain::kMaxCoordinate_m)) {
        fail(path, 0,
             "binary STL facet " + std::to_string(k) +
                 ": non-finite coordinate or one beyond 1e9 m");
      }
    }
    const Eigen::Vector3d nrm(f[0], f[1], f[2]);
    const Eigen::Vector3d v[3] = {{f[3], f[4], f[5]}, {f[6], f[7], f[8]}, {f[9], f[10], f[11]}};
    add_facet(b, nrm, v);
  }
  return b.finish(path, "facets");
}

TriangleMesh parse_stl_ascii(const std::string& path, const std::string& data) {
  text::LineCursor lines(data);
  MeshBuilder b;
  std::string_view line;
  long lineno = 0;
  // Expected statement sequence; each facet is facet/outer/vertex x3/endloop/endfacet.
  enum class St { start, body, loop, vertices, endloop, endfacet, done } st = St::start;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  Eigen::Vector3d v[3];
  int nv = 0;
  auto vec3 = [&](const std::vector<std::string>& t, std::size_t first, const char* what) {
    if (t.size() != first + 3) fail(path, lineno, std::string(what) + ": expected 3 numbers");
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      const std::string& tok = t[first + static_cast<std::size_t>(a)];
      if (!parse_coordinate(tok, p[a])) {
        fail(path, lineno,
             std::string(what) + ": '" + tok +
                 "' is not a finite number within 1e9 m of the origin");
      }
    }
    return p;
  };
  while (lines.next(line)) {
    lineno = lines.number();
    const auto t = split_ws(line);
    if (t.empty()) continue;
    const std::string k = lower(t[0]);
    switch (st) {
      case St::start:
        if (k != "solid") fail(path, lineno, "ASCII STL must start with 'solid'");
        st = St::body;
        break;
      case St::body:
        if (k == "endsolid") {
          st = St::done;
        } else if (k == "facet") {
          if (t.size() < 2 || lower(t[1]) != "normal")
            fail(path, lineno, "expected 'facet normal nx ny nz'");
          n = vec3(t, 2, "facet normal");
          st = St::loop;
        } else {
          fail(path, lineno, "expected 'facet' or 'endsolid', got '" + t[0] + "'");
        }
        break;
      case St::loop:
        if (k != "outer" || t.size() != 2 || lower(t[1]) != "loop")
          fail(path, lineno, "expected 'outer loop'");
        nv = 0;
        st = St::vertices;
        break;
      case St::vertices:
        if (k != "vertex") fail(path, lineno, "expected 'vertex x y z'");
        v[nv++] = vec3(t, 1, "vertex");
        if (nv == 3) st = St::endloop;
        break;
      case St::endloop:
        if (k != "endloop") fail(path, lineno, "expected 'endloop' (facets must be triangles)");
        st = St::endfacet;
        break;
      case St::endfacet:
        if (k != "endfacet") fail(path, lineno, "expected 'endfacet'");
        b.at_line(lineno);
        add_facet(b, n, v);
        st = St::body;
        break;
      case St::done:
        fail(path, lineno, "text after 'endsolid'");
    }
  }
  if (st != St::done) fail(path, lineno, "file ends inside the solid (missing 'endsolid')");
  return b.finish(path, "facets");
}

// One OBJ face statement `f a b c ...`, fan-triangulated.
void add_obj_face(const std::string& path, long lineno, const std::vector<std::string>& t,
                  const std::vector<int>& welded, MeshBuilder& b) {
  if (t.size() < 4) fail(path, lineno, "face needs at least 3 vertices");
  b.at_line(lineno);
  std::vector<int> idx;
  idx.reserve(t.size() - 1);
  const long nvert = static_cast<long>(welded.size());
  for (std::size_t a = 1; a < t.size(); ++a) {
    const std::string first = t[a].substr(0, t[a].find('/'));
    long v = 0;
    if (!text::parse_long(first, v) || v == 0) {
      fail(path, lineno, "face index '" + t[a] + "' is not a non-zero integer");
    }
    const long i0 = v > 0 ? v - 1 : nvert + v;  // negative: relative to the end
    if (i0 < 0 || i0 >= nvert) {
      fail(path, lineno,
           "face index " + std::to_string(v) + " out of range (" + std::to_string(nvert) +
               " vertices so far)");
    }
    idx.push_back(welded[static_cast<std::size_t>(i0)]);
  }
  for (std::size_t a = 1; a + 1 < idx.size(); ++a) b.add_triangle({idx[0], idx[a], idx[a + 1]});
}

std::string read_mesh_file(const std::string& path) {
  try {
    return text::read_file(path, "mesh file");
  } catch (const std::runtime_error& e) {
    throw MeshFormatError(e.what());
  }
}

}  // namespace

TriangleMesh parse_obj(const std::string& file_text, const std::string& path) {
  text::LineCursor lines(file_text);
  MeshBuilder b;
  std::vector<int> welded;  // OBJ vertex k -> merged vertex
  std::string_view raw;
  while (lines.next(raw)) {
    const long lineno = lines.number();
    const auto t = split_ws(raw.substr(0, raw.find('#')));
    if (t.empty()) continue;
    const std::string& k = t[0];
    if (k == "v") {
      if (t.size() != 4 && t.size() != 5) fail(path, lineno, "vertex needs 3 coordinates");
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) {
        const std::string& tok = t[static_cast<std::size_t>(a) + 1];
        if (!parse_coordinate(tok, p[a])) {
          fail(path, lineno,
               "vertex coordinate '" + tok + "' is not a finite number within 1e9 m of the origin");
        }
      }
      welded.push_back(b.add_vertex(p));
    } else if (k == "f") {
      add_obj_face(path, lineno, t, welded, b);
    } else if (k == "vn" || k == "vt" || k == "vp" || k == "o" || k == "g" || k == "s" ||
               k == "l" || k == "p" || k == "usemtl" || k == "mtllib") {
      continue;
    } else {
      fail(path, lineno, "unknown OBJ statement '" + k + "'");
    }
  }
  return b.finish(path, "face statements ('f' lines)");
}

TriangleMesh parse_stl(const std::string& data, const std::string& path) {
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50 * static_cast<std::size_t>(n)) return parse_stl_binary(path, data);
  }
  if (data.compare(0, 5, "solid") == 0) return parse_stl_ascii(path, data);
  fail(path, 0,
       "neither ASCII STL (starts with 'solid') nor binary STL (size 84 + 50 n); " +
           std::to_string(data.size()) + " bytes");
}

TriangleMesh load_obj(const std::string& path) {
  return parse_obj(read_mesh_file(path), path);
}

TriangleMesh load_stl(const std::string& path) {
  return parse_stl(read_mesh_file(path), path);
}

TriangleMesh load_mesh(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  if (ext == "obj") return load_obj(path);
  if (ext == "stl") return load_stl(path);
  fail(path, 0, "unknown mesh format '." + ext + "' (use .obj or .stl)");
}

TriangleMesh scaled(TriangleMesh mesh, double scale) {
  for (auto& v : mesh.vertices_m) v *= scale;
  return mesh;
}

TriangleMesh box_mesh(const Eigen::Vector3d& size_m) {
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size_m;
  for (int k = 0; k < 8; ++k) {
    m.vertices_m.emplace_back((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                              (k & 4) ? h.z() : -h.z());
  }
  // Two counter-clockwise triangles per face, seen from outside.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace bt::contact

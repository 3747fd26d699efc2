#include "contact/heightfield_mesh.h"

#include "contact/scene_ground.h"

#include <stdexcept>

namespace bt::contact {

TriangleMesh heightfield_mesh(const terrain::HeightGrid& g, double base_depth_m) {
  if (!(base_depth_m > 0.0)) throw std::invalid_argument("heightfield base depth must be > 0");
  TriangleMesh m;
  const int nx = g.nx(), ny = g.ny();
  const double zb = g.min_height_m() - base_depth_m;
  auto top = [nx](int i, int j) { return i + nx * j; };
  m.vertices_m.reserve(static_cast<std::size_t>(nx * ny + 2 * (nx + ny)));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      m.vertices_m.emplace_back(g.x0_m() + g.dx_m() * i, g.y0_m() + g.dy_m() * j, g.node(i, j));
    }
  }
  // Surface: diagonal (i, j)-(i+1, j+1), as HeightGrid::triangle.
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      m.triangles.push_back({top(i, j), top(i + 1, j), top(i + 1, j + 1)});
      m.triangles.push_back({top(i, j), top(i + 1, j + 1), top(i, j + 1)});
    }
  }
  // Perimeter nodes, counter-clockwise seen from above.
  std::vector<int> ring;
  for (int i = 0; i < nx - 1; ++i) ring.push_back(top(i, 0));
  for (int j = 0; j < ny - 1; ++j) ring.push_back(top(nx - 1, j));
  for (int i = nx - 1; i > 0; --i) ring.push_back(top(i, ny - 1));
  for (int j = ny - 1; j > 0; --j) ring.push_back(top(0, j));
  const int first_bottom = static_cast<int>(m.vertices_m.size());
  for (int k : ring) {
    const Eigen::Vector3d& p = m.vertices_m[static_cast<std::size_t>(k)];
    m.vertices_m.emplace_back(p.x(), p.y(), zb);
  }
  const int centre = static_cast<int>(m.vertices_m.size());
  m.vertices_m.emplace_back(0.5 * (g.x0_m() + g.x1_m()), 0.5 * (g.y0_m() + g.y1_m()), zb);
  const int n = static_cast<int>(ring.size());
  for (int k = 0; k < n; ++k) {
    const int ta = ring[static_cast<std::size_t>(k)];
    const int tb = ring[static_cast<std::size_t>((k + 1) % n)];
    const int ba = first_bottom + k, bb = first_bottom + (k + 1) % n;
    m.triangles.push_back({ta, ba, bb});
    m.triangles.push_back({ta, bb, tb});
    m.triangles.push_back({centre, bb, ba});
  }
  return m;
}

double fcl_heightfield_bytes(int nx, int ny) {
  const std::size_t cells = static_cast<std::size_t>(nx - 1) * static_cast<std::size_t>(ny - 1);
  const std::size_t ring = 2 * static_cast<std::size_t>(nx - 1 + ny - 1);
  const std::size_t vertices =
      static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + ring + 1;
  return mesh_object_bytes(vertices, 2 * cells + 3 * ring);
}

}  // namespace bt::contact

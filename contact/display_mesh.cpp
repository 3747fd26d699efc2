#include "contact/display_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bt::contact {

namespace {
int add_vertex(DisplayMesh& out, const Eigen::Vector3d& p) {
  out.vertices_m.push_back(p);
  return static_cast<int>(out.vertices_m.size()) - 1;
}
void add_triangle(DisplayMesh& out, int a, int b, int c, int object) {
  out.triangles.push_back({a, b, c});
  out.object.push_back(object);
}
}  // namespace

void append_plane_patch(const Eigen::Vector3d& n, double offset_m, const Aabb& region_W, int object,
                        DisplayMesh& out) {
  const Eigen::Vector3d mid = 0.5 * (region_W.lo_W + region_W.hi_W);
  const Eigen::Vector3d c = mid - (n.dot(mid) - offset_m) * n;
  const double h = std::max(0.5 * (region_W.hi_W - region_W.lo_W).norm(), 1e-3);
  // Tangents t1, t2 with t1 x t2 = n: the patch faces along n (out of the solid).
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = (a - a.dot(n) * n).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  const int v0 = add_vertex(out, c - h * t1 - h * t2);
  const int v1 = add_vertex(out, c + h * t1 - h * t2);
  const int v2 = add_vertex(out, c + h * t1 + h * t2);
  const int v3 = add_vertex(out, c - h * t1 + h * t2);
  add_triangle(out, v0, v1, v2, object);
  add_triangle(out, v0, v2, v3, object);
}

void append_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WS, int object,
                 DisplayMesh& out) {
  const int base = static_cast<int>(out.vertices_m.size());
  for (const Eigen::Vector3d& v : mesh.vertices_m) out.vertices_m.push_back(X_WS * v);
  for (const auto& t : mesh.triangles)
    add_triangle(out, base + t[0], base + t[1], base + t[2], object);
}

void append_sphere(double radius_m, const Eigen::Isometry3d& X_WS, int object, DisplayMesh& out) {
  constexpr int kLon = 24, kLat = 12;
  const double pi = std::numbers::pi;
  const int north = add_vertex(out, X_WS * Eigen::Vector3d(0.0, 0.0, radius_m));
  const int first = static_cast<int>(out.vertices_m.size());
  for (int i = 1; i < kLat; ++i) {
    const double th = pi * i / kLat;
    for (int k = 0; k < kLon; ++k) {
      const double ph = 2.0 * pi * k / kLon;
      add_vertex(out,
                 X_WS * (radius_m * Eigen::Vector3d(std::sin(th) * std::cos(ph),
                                                    std::sin(th) * std::sin(ph), std::cos(th))));
    }
  }
  const int south = add_vertex(out, X_WS * Eigen::Vector3d(0.0, 0.0, -radius_m));
  auto at = [&](int ring, int k) { return first + ring * kLon + (k % kLon); };
  for (int k = 0; k < kLon; ++k) {
    add_triangle(out, north, at(0, k), at(0, k + 1), object);
    add_triangle(out, south, at(kLat - 2, k + 1), at(kLat - 2, k), object);
  }
  for (int r = 0; r + 1 < kLat - 1; ++r) {
    for (int k = 0; k < kLon; ++k) {
      add_triangle(out, at(r, k), at(r + 1, k), at(r + 1, k + 1), object);
      add_triangle(out, at(r, k), at(r + 1, k + 1), at(r, k + 1), object);
    }
  }
}

void append_cylinder(double radius_m, double length_m, const Eigen::Isometry3d& X_WS, int object,
                     DisplayMesh& out) {
  constexpr int kSides = 48;
  const double hz = 0.5 * length_m;
  const int top = add_vertex(out, X_WS * Eigen::Vector3d(0.0, 0.0, hz));
  const int bottom = add_vertex(out, X_WS * Eigen::Vector3d(0.0, 0.0, -hz));
  const int first = static_cast<int>(out.vertices_m.size());
  for (int k = 0; k < kSides; ++k) {
    const double ph = 2.0 * std::numbers::pi * k / kSides;
    const double x = radius_m * std::cos(ph), y = radius_m * std::sin(ph);
    add_vertex(out, X_WS * Eigen::Vector3d(x, y, hz));
    add_vertex(out, X_WS * Eigen::Vector3d(x, y, -hz));
  }
  auto up = [&](int k) { return first + 2 * (k % kSides); };
  auto dn = [&](int k) { return first + 2 * (k % kSides) + 1; };
  for (int k = 0; k < kSides; ++k) {
    add_triangle(out, top, up(k), up(k + 1), object);
    add_triangle(out, bottom, dn(k + 1), dn(k), object);
    add_triangle(out, dn(k), dn(k + 1), up(k + 1), object);
    add_triangle(out, dn(k), up(k + 1), up(k), object);
  }
}

void append_grid_surface(const terrain::HeightGrid& g, const Aabb& region_W, int object,
                         DisplayMesh& out) {
  auto cell_range = [](double lo, double hi, double x0, double dx, int n, int& a, int& b) {
    a = std::clamp(static_cast<int>(std::floor((lo - x0) / dx)), 0, n - 1);
    b = std::clamp(static_cast<int>(std::ceil((hi - x0) / dx)), 0, n - 1);
  };
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  cell_range(region_W.lo_W.x(), region_W.hi_W.x(), g.x0_m(), g.dx_m(), g.nx(), i0, i1);
  cell_range(region_W.lo_W.y(), region_W.hi_W.y(), g.y0_m(), g.dy_m(), g.ny(), j0, j1);
  if (i1 <= i0 || j1 <= j0) return;
  const int base = static_cast<int>(out.vertices_m.size());
  const int w = i1 - i0 + 1;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      out.vertices_m.emplace_back(g.x0_m() + i * g.dx_m(), g.y0_m() + j * g.dy_m(), g.node(i, j));
  auto at = [&](int i, int j) { return base + (i - i0) + w * (j - j0); };
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      // The diagonal (i, j)-(i+1, j+1), as HeightGrid splits the cell.
      add_triangle(out, at(i, j), at(i + 1, j), at(i + 1, j + 1), object);
      add_triangle(out, at(i, j), at(i + 1, j + 1), at(i, j + 1), object);
    }
  }
}

void PlaneGround::display_mesh(const Aabb& region_W, DisplayMesh& out) const {
  append_plane_patch(normal_W_, offset_m_, region_W, 0, out);
}

}  // namespace bt::contact

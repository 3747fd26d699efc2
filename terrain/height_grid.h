// A regular grid of ground heights z = h(x, y) and the surface it defines.
//
// The surface is piecewise linear: every cell is split into two triangles by the
// diagonal from node (i, j) to node (i+1, j+1), and the height is interpolated
// linearly on each triangle. This is the surface both contact back-ends use (the
// FCL mesh path triangulates exactly these triangles, the grid fast path intersects
// them directly), so the two agree to rounding. It equals bilinear interpolation at
// the nodes and along the cell edges; inside a cell the two differ by at most
// |h00 - h10 - h01 + h11| / 4 (at the cell centre). The normal is the per-triangle
// normal, constant on each triangle.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace bt::terrain {

// Largest coordinate (m) a ground geometry may have, heights and extents alike. Far
// beyond any terrain, and far below sqrt(DBL_MAX) ~ 1.3e154, past which the squares in
// FCL's bounding-volume fit overflow to inf/NaN (docs/contact.md).
inline constexpr double kMaxCoordinate_m = 1e9;

class HeightGrid {
 public:
  // nx × ny nodes; node (i, j) sits at (x0_m + i dx_m, y0_m + j dy_m) with height
  // heights_m[i + nx j]. Throws std::invalid_argument with a clear message for fewer
  // than 2 × 2 nodes, non-positive or non-finite cell sizes, non-finite heights, a
  // height or extent beyond kMaxCoordinate_m, or a size mismatch.
  HeightGrid(int nx, int ny, double x0_m, double y0_m, double dx_m, double dy_m,
             std::vector<double> heights_m);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double x0_m() const { return x0_; }
  double y0_m() const { return y0_; }
  double dx_m() const { return dx_; }
  double dy_m() const { return dy_; }
  double x1_m() const { return x0_ + dx_ * (nx_ - 1); }  // last node column
  double y1_m() const { return y0_ + dy_ * (ny_ - 1); }  // last node row
  double min_height_m() const { return hmin_; }
  double max_height_m() const { return hmax_; }
  double node(int i, int j) const { return h_[static_cast<std::size_t>(i + nx_ * j)]; }
  const std::vector<double>& heights_m() const { return h_; }

  // True if (x, y) lies inside the grid's extent (closed).
  bool contains(double x_m, double y_m) const {
    return x_m >= x0_ && x_m <= x1_m() && y_m >= y0_ && y_m <= y1_m();
  }

  // One triangle of the surface: z = a + sx * x + sy * y in world x, y.
  struct Plane {
    double a = 0.0, sx = 0.0, sy = 0.0;
    double at(double x, double y) const { return a + sx * x + sy * y; }
    Eigen::Vector3d normal() const { return Eigen::Vector3d(-sx, -sy, 1.0).normalized(); }
  };
  // The triangle plane of cell (i, j); upper = false for the triangle with u >= v
  // (nodes (i,j), (i+1,j), (i+1,j+1)), true for the one with v > u.
  Plane triangle(int i, int j, bool upper) const;

  // Cell and local coordinates u, v in [0, 1] of a point (clamped to the grid).
  void locate(double x_m, double y_m, int& i, int& j, double& u, double& v) const;

  // Surface height and upward unit normal at (x, y) (clamped to the grid's extent).
  double height(double x_m, double y_m) const;
  Eigen::Vector3d normal(double x_m, double y_m) const;

  std::string describe() const;

 private:
  int nx_, ny_;
  double x0_, y0_, dx_, dy_;
  std::vector<double> h_;
  double hmin_ = 0.0, hmax_ = 0.0;
};

}  // namespace bt::terrain

#include "terrain/height_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace bt::terrain {

HeightGrid::HeightGrid(int nx, int ny, double x0_m, double y0_m, double dx_m, double dy_m,
                       std::vector<double> heights_m)
    : nx_(nx), ny_(ny), x0_(x0_m), y0_(y0_m), dx_(dx_m), dy_(dy_m), h_(std::move(heights_m)) {
  if (nx < 2 || ny < 2) {
    std::ostringstream s;
    s << "heightfield has " << nx << " x " << ny
      << " nodes; at least 2 x 2 are needed to form one cell";
    throw std::invalid_argument(s.str());
  }
  if (!(dx_m > 0.0) || !(dy_m > 0.0) || !std::isfinite(dx_m) || !std::isfinite(dy_m)) {
    std::ostringstream s;
    s << "heightfield cell size " << dx_m << " x " << dy_m << " m must be finite and > 0";
    throw std::invalid_argument(s.str());
  }
  if (!std::isfinite(x0_m) || !std::isfinite(y0_m)) {
    throw std::invalid_argument("heightfield origin must be finite");
  }
  if (h_.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)) {
    std::ostringstream s;
    s << "heightfield has " << h_.size() << " heights, expected " << nx << " x " << ny;
    throw std::invalid_argument(s.str());
  }
  for (std::size_t k = 0; k < h_.size(); ++k) {
    if (!std::isfinite(h_[k])) {
      std::ostringstream s;
      s << "heightfield node (i=" << k % static_cast<std::size_t>(nx)
        << ", j=" << k / static_cast<std::size_t>(nx) << ") has a non-finite height (NaN or inf)";
      throw std::invalid_argument(s.str());
    }
  }
  const auto [lo, hi] = std::minmax_element(h_.begin(), h_.end());
  hmin_ = *lo;
  hmax_ = *hi;
  const double reach = std::max({std::abs(x0_m), std::abs(y0_m), std::abs(x1_m()), std::abs(y1_m()),
                                 std::abs(hmin_), std::abs(hmax_)});
  if (!(reach <= kMaxCoordinate_m)) {
    std::ostringstream s;
    s << "heightfield reaches " << reach << " m from the origin (extent x " << x0_m << " .. "
      << x1_m() << ", y " << y0_m << " .. " << y1_m() << ", heights " << hmin_ << " .. " << hmax_
      << " m); coordinates are limited to 1e9 m";
    throw std::invalid_argument(s.str());
  }
}

HeightGrid::Plane HeightGrid::triangle(int i, int j, bool upper) const {
  const double h00 = node(i, j), h10 = node(i + 1, j);
  const double h01 = node(i, j + 1), h11 = node(i + 1, j + 1);
  Plane p;
  if (!upper) {  // nodes 00, 10, 11: h = h00 + (h10 - h00) u + (h11 - h10) v
    p.sx = (h10 - h00) / dx_;
    p.sy = (h11 - h10) / dy_;
  } else {  // nodes 00, 11, 01: h = h00 + (h11 - h01) u + (h01 - h00) v
    p.sx = (h11 - h01) / dx_;
    p.sy = (h01 - h00) / dy_;
  }
  const double xi = x0_ + dx_ * i, yj = y0_ + dy_ * j;
  p.a = h00 - p.sx * xi - p.sy * yj;
  return p;
}

void HeightGrid::locate(double x_m, double y_m, int& i, int& j, double& u, double& v) const {
  const double fx = std::clamp((x_m - x0_) / dx_, 0.0, static_cast<double>(nx_ - 1));
  const double fy = std::clamp((y_m - y0_) / dy_, 0.0, static_cast<double>(ny_ - 1));
  i = std::min(static_cast<int>(fx), nx_ - 2);
  j = std::min(static_cast<int>(fy), ny_ - 2);
  u = fx - i;
  v = fy - j;
}

double HeightGrid::height(double x_m, double y_m) const {
  int i = 0, j = 0;
  double u = 0.0, v = 0.0;
  locate(x_m, y_m, i, j, u, v);
  const double h00 = node(i, j), h10 = node(i + 1, j);
  const double h01 = node(i, j + 1), h11 = node(i + 1, j + 1);
  return u >= v ? h00 + (h10 - h00) * u + (h11 - h10) * v : h00 + (h11 - h01) * u + (h01 - h00) * v;
}

Eigen::Vector3d HeightGrid::normal(double x_m, double y_m) const {
  int i = 0, j = 0;
  double u = 0.0, v = 0.0;
  locate(x_m, y_m, i, j, u, v);
  return triangle(i, j, v > u).normal();
}

std::string HeightGrid::describe() const {
  std::ostringstream s;
  s << "heightfield " << nx_ << "x" << ny_ << " nodes, cell " << dx_ << "x" << dy_ << " m, x ["
    << x0_ << ", " << x1_m() << "] y [" << y0_ << ", " << y1_m() << "] z [" << hmin_ << ", "
    << hmax_ << "] m";
  return s.str();
}

}  // namespace bt::terrain

#include "terrain/soil_grid.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace bt::terrain {
namespace {
long floor_div(long a, long b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
}  // namespace

SoilGrid::SoilGrid(const SoilParams& p, double height_m) : p_(p), height_m_(height_m) {
  validate(p_);
  if (!std::isfinite(height_m)) throw std::invalid_argument("soil surface height must be finite");
  inv_cell_ = 1.0 / p_.cell_m;
}

SoilGrid::SoilGrid(const SoilParams& p, std::shared_ptr<const HeightGrid> surface)
    : p_(p), grid_(std::move(surface)) {
  validate(p_);
  if (!grid_) throw std::invalid_argument("soil surface grid is null");
  inv_cell_ = 1.0 / p_.cell_m;
}

long SoilGrid::cell_x(double x_m) const {
  return static_cast<long>(std::floor(x_m * inv_cell_));
}
long SoilGrid::cell_y(double y_m) const {
  return static_cast<long>(std::floor(y_m * inv_cell_));
}

const SoilCell* SoilGrid::find(long ix, long iy) const {
  const auto it = index_.find(key(floor_div(ix, kTile), floor_div(iy, kTile)));
  if (it == index_.end()) return nullptr;
  const Tile& t = tiles_[it->second];
  const int k = static_cast<int>((ix - floor_div(ix, kTile) * kTile) +
                                 kTile * (iy - floor_div(iy, kTile) * kTile));
  if (!((t.used >> k) & 1u)) return nullptr;
  return &t.cell[static_cast<std::size_t>(k)];
}

SoilCell& SoilGrid::touch(long ix, long iy) {
  const long tx = floor_div(ix, kTile), ty = floor_div(iy, kTile);
  auto [it, added] = index_.try_emplace(key(tx, ty), static_cast<std::uint32_t>(tiles_.size()));
  if (added) tiles_.emplace_back();
  Tile& t = tiles_[it->second];
  const int k = static_cast<int>((ix - tx * kTile) + kTile * (iy - ty * kTile));
  if (!((t.used >> k) & 1u)) {
    t.used |= std::uint64_t{1} << k;
    if (touched_ == 0) {
      bx0_ = bx1_ = ix;
      by0_ = by1_ = iy;
    } else {
      bx0_ = std::min(bx0_, ix);
      bx1_ = std::max(bx1_, ix);
      by0_ = std::min(by0_, iy);
      by1_ = std::max(by1_, iy);
    }
    ++touched_;
  }
  return t.cell[static_cast<std::size_t>(k)];
}

void SoilGrid::fill_patch(Patch& patch, long ix0, long iy0, long ix1, long iy1) {
  const long tx0 = floor_div(ix0, kTile), ty0 = floor_div(iy0, kTile);
  const long tx1 = floor_div(ix1, kTile), ty1 = floor_div(iy1, kTile);
  patch.tx0_ = tx0;
  patch.ty0_ = ty0;
  patch.ntx_ = tx1 - tx0 + 1;
  patch.tiles_.clear();
  for (long ty = ty0; ty <= ty1; ++ty) {
    for (long tx = tx0; tx <= tx1; ++tx) {
      const auto it = index_.find(key(tx, ty));
      patch.tiles_.push_back(it == index_.end() ? nullptr : &tiles_[it->second]);
    }
  }
}

std::size_t SoilGrid::bytes() const {
  // Tiles plus the index: buckets and one node (key, value, next pointer, hash) per tile.
  return tiles_.size() * sizeof(Tile) + index_.bucket_count() * sizeof(void*) +
         index_.size() * (sizeof(std::uint64_t) + sizeof(std::uint32_t) + 2 * sizeof(void*));
}

bool SoilGrid::touched_bounds(long& ix0, long& iy0, long& ix1, long& iy1) const {
  if (touched_ == 0) return false;
  ix0 = bx0_;
  iy0 = by0_;
  ix1 = bx1_;
  iy1 = by1_;
  return true;
}

CellRaster SoilGrid::surface_cells(int margin) const {
  CellRaster r;
  long ix0, iy0, ix1, iy1;
  if (!touched_bounds(ix0, iy0, ix1, iy1)) return r;
  ix0 -= margin;
  iy0 -= margin;
  ix1 += margin;
  iy1 += margin;
  r.ncols = ix1 - ix0 + 1;
  r.nrows = iy1 - iy0 + 1;
  r.x_ll_m = static_cast<double>(ix0) * p_.cell_m;
  r.y_ll_m = static_cast<double>(iy0) * p_.cell_m;
  r.dx_m = r.dy_m = p_.cell_m;
  r.values_north_first.reserve(static_cast<std::size_t>(r.ncols * r.nrows));
  for (long iy = iy1; iy >= iy0; --iy) {  // first row northmost
    for (long ix = ix0; ix <= ix1; ++ix) {
      r.values_north_first.push_back(surface0_m(cell_center_x(ix), cell_center_y(iy)) -
                                     plastic_sinkage_m(ix, iy));
    }
  }
  return r;
}

std::string SoilGrid::esri_ascii(int margin) const {
  const CellRaster r = surface_cells(margin);
  if (r.values_north_first.empty()) return {};
  std::string out;
  out.reserve(r.values_north_first.size() * 12 + 256);
  char buf[64];
  auto num = [&](double v) {
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, res.ptr);
  };
  out += "ncols " + std::to_string(r.ncols) + "\nnrows " + std::to_string(r.nrows) + "\nxllcorner ";
  num(r.x_ll_m);
  out += "\nyllcorner ";
  num(r.y_ll_m);
  out += "\ncellsize ";
  num(r.dx_m);
  out += "\nNODATA_value -9999\n";
  std::size_t k = 0;
  for (long row = 0; row < r.nrows; ++row) {
    for (long col = 0; col < r.ncols; ++col) {
      if (col != 0) out += ' ';
      num(r.values_north_first[k++]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace bt::terrain

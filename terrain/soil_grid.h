// The state of the deformable soil: vertical columns of side cell_m on a regular grid
// over the undisturbed surface (a level plane or a HeightGrid), stored sparsely in
// 8 x 8 tiles that are allocated when the tyre first loads a column in them, so a long
// track costs memory only along the rut. Column (ix, iy) covers
// [ix cell_m, (ix + 1) cell_m) x [iy cell_m, (iy + 1) cell_m) in world x, y.
//
// Only the tyre's commit() changes the state (Newton trial evaluations read it).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "terrain/height_grid.h"
#include "terrain/raster_io.h"
#include "terrain/soil_params.h"

namespace bt::terrain {

struct SoilCell {
  // Single precision keeps a column at 16 bytes; 6e-8 relative is far below any
  // sinkage that matters (3 nm at 5 cm).
  float plastic_sinkage_m = 0.0f;  // (m) s_p: where the unloaded column rests, below the
                                   // undisturbed surface (the rut depth; negative for a
                                   // bulldozed heap above it)
  float max_sinkage_m = 0.0f;      // (m) largest sinkage reached
  float max_pressure_Pa = 0.0f;    // (Pa) largest pressure reached
  float shear_disp_m = 0.0f;       // (m) Janosi j: slip distance of the tread over this
                                   // column since it was last unloaded (0 when unloaded)
};

class SoilGrid {
 public:
  // Level undisturbed surface at height_m.
  SoilGrid(const SoilParams& p, double height_m);
  // Undisturbed surface from a heightfield (clamped beyond its extent).
  SoilGrid(const SoilParams& p, std::shared_ptr<const HeightGrid> surface);

  const SoilParams& params() const { return p_; }
  double cell_m() const { return p_.cell_m; }

  // Undisturbed surface height at (x, y).
  double surface0_m(double x_m, double y_m) const {
    return grid_ ? grid_->height(x_m, y_m) : height_m_;
  }

  // A level plane (surface0_m the same everywhere), no heightfield.
  bool level() const { return !grid_; }

  long cell_x(double x_m) const;
  long cell_y(double y_m) const;
  double cell_center_x(long ix) const { return (static_cast<double>(ix) + 0.5) * p_.cell_m; }
  double cell_center_y(long iy) const { return (static_cast<double>(iy) + 0.5) * p_.cell_m; }

  // The column's state, or null if it was never loaded (virgin: s_p = 0).
  const SoilCell* find(long ix, long iy) const;
  double plastic_sinkage_m(long ix, long iy) const {
    const SoilCell* c = find(ix, iy);
    return c ? static_cast<double>(c->plastic_sinkage_m) : 0.0;
  }
  double shear_disp_m(long ix, long iy) const {
    const SoilCell* c = find(ix, iy);
    return c ? static_cast<double>(c->shear_disp_m) : 0.0;
  }
  // The column's state, allocating its tile if needed.
  SoilCell& touch(long ix, long iy);

 private:
  struct Tile;

 public:
  // Direct lookup over a box of columns: the tiles covering it are fetched once (one
  // hash lookup per tile, not per column), then a column costs index arithmetic. Valid
  // until the next touch() that allocates a tile inside the box (the columns it returns
  // stay valid: tiles never move).
  class Patch {
   public:
    // The column's state, or null if it was never loaded; (ix, iy) inside the box.
    SoilCell* find(long ix, long iy) const;
    std::size_t bytes() const { return tiles_.capacity() * sizeof(Tile*); }

   private:
    friend class SoilGrid;
    long tx0_ = 0, ty0_ = 0, ntx_ = 0;
    std::vector<Tile*> tiles_;  // row-major over the box's tiles, null where none
  };
  // Fills `patch` (its storage is reused) for the box ix0..ix1 x iy0..iy1 (inclusive).
  // Reads the grid only: threads may fill their own patches at once (no touch() meanwhile).
  void fill_patch(Patch& patch, long ix0, long iy0, long ix1, long iy1);

  std::size_t touched_cells() const { return touched_; }
  // An upper bound of the highest heap above the undisturbed surface (bulldozing; 0
  // without): the tyre looks this much further for the soil under its tread.
  double max_heap_m() const { return max_heap_m_; }
  void note_heap_m(double h_m) { max_heap_m_ = std::max(max_heap_m_, h_m); }
  // Heap bytes held by the state (tiles, their index).
  std::size_t bytes() const;
  // Bounding box of the touched columns (false when none).
  bool touched_bounds(long& ix0, long& iy0, long& ix1, long& iy1) const;

  // The current surface (undisturbed height minus plastic sinkage, at the column
  // centres) over the touched columns plus `margin` columns, as an ESRI ASCII grid:
  // readable back as the undisturbed surface of another soil run, and by GIS tools.
  // Empty string when nothing was touched.
  std::string esri_ascii(int margin) const;
  // The same surface as cells (empty when nothing was touched), for soil_final.tif.
  CellRaster surface_cells(int margin) const;

  // The georeferencing of a surface read through GDAL, so the final surface is written
  // in the same CRS; null for a plane or an ESRI ASCII surface (world coordinates).
  void set_georef(const RasterGeoref& g) { georef_ = g; }
  const RasterGeoref* georef() const { return georef_ ? &*georef_ : nullptr; }

  // Normal-force weighted statistics kept by the tyre (for outputs).
  static constexpr int kTile = 8;

 private:
  struct Tile {
    std::array<SoilCell, kTile * kTile> cell{};
    std::uint64_t used = 0;  // bit per touched column
  };
  static std::uint64_t key(long tx, long ty) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) |
           static_cast<std::uint32_t>(ty);
  }

  SoilParams p_;
  double height_m_ = 0.0;
  std::shared_ptr<const HeightGrid> grid_;
  std::optional<RasterGeoref> georef_;
  double inv_cell_ = 1.0;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::deque<Tile> tiles_;  // stable, no capacity doubling
  std::size_t touched_ = 0;
  double max_heap_m_ = 0.0;
  long bx0_ = 0, by0_ = 0, bx1_ = -1, by1_ = -1;
};

inline SoilCell* SoilGrid::Patch::find(long ix, long iy) const {
  // Tiles are 8 x 8: the shift and mask are floor division and modulo for negative
  // indices too.
  static_assert(kTile == 8);
  const long tx = ix >> 3, ty = iy >> 3;
  Tile* t = tiles_[static_cast<std::size_t>((tx - tx0_) + ntx_ * (ty - ty0_))];
  if (!t) return nullptr;
  const int k = static_cast<int>((ix & 7) + kTile * (iy & 7));
  if (!((t->used >> k) & 1u)) return nullptr;
  return &t->cell[static_cast<std::size_t>(k)];
}

}  // namespace bt::terrain

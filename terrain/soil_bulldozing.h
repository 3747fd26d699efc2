// Bulldozing on the soil grid (docs/soil.md#bulldozing), after Chrono's SCM: the soil a
// step displaces plastically from under the tyre is moved to the columns around the
// contact, where it forms berms, which are then eroded down to the angle of repose.
//
// Volume. At an accepted step the contact columns (those carrying pressure) sink
// plastically by ds_p each: V = sum ds_p cell^2 is displaced. A fraction f (the flow
// factor, in [0, 1]) of it is moved, the rest is taken as compacted. The moved volume is
// shared equally by the receiving ring: the columns outside the contact that share an
// edge with a contact column and are not rutted (s_p <= 0: the rut behind the patch gets
// nothing, unless no ring column qualifies). Each receiver's s_p falls by
// f V / (n cell^2): its surface, z0 - s_p, rises (s_p < 0 is a heap above the
// undisturbed surface).
//
// Erosion. Then `passes` sweeps over the columns that received material and those the
// tread released at this step (and, within each sweep, every column the material
// reaches, so the domain grows as the berm spreads):
// where two edge neighbours, neither in contact, differ in surface height by more than
// tan(angle) cell, half the excess moves from the higher to the lower one, which leaves
// that pair exactly at the angle. Each move conserves volume; contact columns neither
// give nor receive (the tread holds them).
#pragma once

#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "terrain/soil_grid.h"

namespace bt::terrain {

using ColumnIndex = std::pair<long, long>;  // (ix, iy)

class SoilBulldozer {
 public:
  // contact: the columns in contact at this step (each once); released: those in
  // contact at the previous step (erosion also starts from them); displaced_m3: the
  // volume the contact's plastic sinkage grew by. Uses the grid's bulldozing parameters.
  void apply(SoilGrid& grid, const std::vector<ColumnIndex>& contact,
             const std::vector<ColumnIndex>& released, double displaced_m3);

  // The ring of `contact` (columns outside it sharing an edge with it), in a fixed order.
  const std::vector<ColumnIndex>& ring(const std::vector<ColumnIndex>& contact);

  // Erosion alone: `passes` sweeps starting from `seeds`, never touching `contact`.
  void erode(SoilGrid& grid, const std::vector<ColumnIndex>& contact,
             const std::vector<ColumnIndex>& seeds, int passes, double tan_angle);

 private:
  static std::uint64_t key(long ix, long iy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
           static_cast<std::uint32_t>(iy);
  }
  void set_contact(const std::vector<ColumnIndex>& contact);
  std::unordered_set<std::uint64_t> contact_set_, seen_;
  std::vector<ColumnIndex> ring_, receivers_, seeds_, active_;
};

}  // namespace bt::terrain

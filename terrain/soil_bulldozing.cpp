#include "terrain/soil_bulldozing.h"

#include <cmath>
#include <numbers>

namespace bt::terrain {
namespace {
constexpr long kNx[4] = {1, -1, 0, 0};
constexpr long kNy[4] = {0, 0, 1, -1};

double surface_m(const SoilGrid& g, long ix, long iy) {
  return g.surface0_m(g.cell_center_x(ix), g.cell_center_y(iy)) - g.plastic_sinkage_m(ix, iy);
}
}  // namespace

void SoilBulldozer::set_contact(const std::vector<ColumnIndex>& contact) {
  contact_set_.clear();
  for (const auto& [ix, iy] : contact) contact_set_.insert(key(ix, iy));
}

const std::vector<ColumnIndex>& SoilBulldozer::ring(const std::vector<ColumnIndex>& contact) {
  set_contact(contact);
  ring_.clear();
  seen_.clear();
  for (const auto& [ix, iy] : contact) {
    for (int d = 0; d < 4; ++d) {
      const long jx = ix + kNx[d], jy = iy + kNy[d];
      const std::uint64_t k = key(jx, jy);
      if (contact_set_.count(k) != 0 || !seen_.insert(k).second) continue;
      ring_.emplace_back(jx, jy);
    }
  }
  return ring_;
}

void SoilBulldozer::apply(SoilGrid& grid, const std::vector<ColumnIndex>& contact,
                          const std::vector<ColumnIndex>& released, double displaced_m3) {
  const SoilParams& p = grid.params();
  receivers_.clear();
  const double moved_m3 = p.bulldozing_flow_factor * displaced_m3;
  if (moved_m3 > 0.0 && !contact.empty()) {
    // The soil flows out of the rut, not back into it: the ring's columns the tyre has
    // already pressed down (the rut behind the patch) receive nothing, unless there is
    // no other (then all of them share it, so the volume is kept).
    for (const auto& [ix, iy] : ring(contact)) {
      if (!(grid.plastic_sinkage_m(ix, iy) > 0.0)) receivers_.emplace_back(ix, iy);
    }
    if (receivers_.empty()) receivers_ = ring_;
  }
  if (!receivers_.empty()) {
    // Equal shares: each receiver's surface rises by the same height.
    const double rise_m =
        moved_m3 / (static_cast<double>(receivers_.size()) * grid.cell_m() * grid.cell_m());
    for (const auto& [ix, iy] : receivers_) {
      SoilCell& c = grid.touch(ix, iy);
      c.plastic_sinkage_m = static_cast<float>(static_cast<double>(c.plastic_sinkage_m) - rise_m);
    }
  }
  // Erosion from the receivers and from the columns the tread has just released: a berm
  // beside the patch slumps into the rut as soon as the rut is free.
  seeds_ = receivers_;
  seeds_.insert(seeds_.end(), released.begin(), released.end());
  if (seeds_.empty()) return;
  const double tan_angle = std::tan(p.bulldozing_erosion_angle_deg * std::numbers::pi / 180.0);
  erode(grid, contact, seeds_, p.bulldozing_smoothing_passes, tan_angle);
  // Only the receivers and the columns erosion reached can have risen.
  for (const std::vector<ColumnIndex>* v : {&receivers_, &active_}) {
    for (const auto& [ix, iy] : *v) grid.note_heap_m(-grid.plastic_sinkage_m(ix, iy));
  }
}

void SoilBulldozer::erode(SoilGrid& grid, const std::vector<ColumnIndex>& contact,
                          const std::vector<ColumnIndex>& seeds, int passes, double tan_angle) {
  set_contact(contact);
  active_.clear();
  seen_.clear();
  for (const auto& [ix, iy] : seeds) {
    if (contact_set_.count(key(ix, iy)) == 0 && seen_.insert(key(ix, iy)).second)
      active_.emplace_back(ix, iy);
  }
  const double cell = grid.cell_m();
  const double max_step_m = tan_angle * cell;  // steepest height step between neighbours
  // Excesses below this are left: they would only cascade negligible amounts down the
  // whole flank of a berm at every pass.
  const double min_excess_m = 1e-4 * max_step_m;
  for (int pass = 0; pass < passes; ++pass) {
    // Columns reached in this pass are swept in it too: the soil runs down the berm's
    // flank as far as the slope exceeds the angle (the domain is never a fixed box).
    for (std::size_t a = 0; a < active_.size(); ++a) {
      const auto [ix, iy] = active_[a];
      for (int d = 0; d < 4; ++d) {
        const long jx = ix + kNx[d], jy = iy + kNy[d];
        if (contact_set_.count(key(jx, jy)) != 0) continue;
        const double dh = surface_m(grid, ix, iy) - surface_m(grid, jx, jy);
        if (!(std::abs(dh) > max_step_m + min_excess_m)) continue;
        // Half the excess down the slope puts this pair exactly at the angle.
        const double m = 0.5 * (std::abs(dh) - max_step_m);
        const bool down = dh > 0.0;  // from (ix, iy) to (jx, jy)
        SoilCell& hi = down ? grid.touch(ix, iy) : grid.touch(jx, jy);
        SoilCell& lo = down ? grid.touch(jx, jy) : grid.touch(ix, iy);
        hi.plastic_sinkage_m = static_cast<float>(static_cast<double>(hi.plastic_sinkage_m) + m);
        lo.plastic_sinkage_m = static_cast<float>(static_cast<double>(lo.plastic_sinkage_m) - m);
        if (seen_.insert(key(jx, jy)).second) active_.emplace_back(jx, jy);
      }
    }
  }
}

}  // namespace bt::terrain

// SoilContact's spans (soil_contact.h): the columns between two adjacent elements' rays
// of one layer, grouped, with their circumferential weights.
#include <algorithm>
#include <cmath>

#include "beamtire/soil_contact.h"
#include "terrain/soil_law.h"

namespace bt::beamtire {

namespace {
// Whether a row of columns (x fixed, y in [y_lo, y_hi], undisturbed heights in
// [z_lo, z_hi]) can hold a point of the wedge seen from O between the directions at
// angles lo and hi from er toward et: at cos(lo) - ar sin(lo) >= 0 and
// at cos(hi) - ar sin(hi) < 0 somewhere. Both are linear in (y, z), so their extremes
// over the rectangle are at its corners.
bool row_meets_wedge(double dx, double y_lo, double y_hi, double z_lo, double z_hi,
                     const Eigen::Vector3d& O, const Eigen::Vector3d& er, const Eigen::Vector3d& et,
                     double cl, double sl, double ch, double sh) {
  constexpr double kMargin_m = 1e-9;  // far above round-off, far below a cell
  double lo_max = -1e300, hi_min = 1e300;
  for (const double y : {y_lo, y_hi}) {
    for (const double z : {z_lo, z_hi}) {
      const Eigen::Vector3d d(dx, y - O.y(), z - O.z());
      const double ar = d.dot(er), at = d.dot(et);
      lo_max = std::max(lo_max, at * cl - ar * sl);
      hi_min = std::min(hi_min, at * ch - ar * sh);
    }
  }
  return lo_max >= -kMargin_m && hi_min < kMargin_m;
}
}  // namespace

bool SoilContact::frames_span(const SoilElementGeom& g) {
  // At the committed pose this ray faced the ground.
  return (g.has_ref ? g.ref_e_r_W : g.e_r_W).z() < -1e-3;
}

void SoilContact::build_span(int a, const SoilElementGeom& g, std::vector<Group>& groups,
                             std::vector<Column>& columns, SpanBlock& blk) {
  const auto e = static_cast<std::size_t>(g.element);
  const bool is_a = g.element == a;
  const Eigen::Vector3d& O = g.has_ref ? g.ref_origin_W : g.origin_W;
  const Eigen::Vector3d& er = g.has_ref ? g.ref_e_r_W : g.e_r_W;
  const Eigen::Vector3d& et0 = g.has_ref ? g.ref_e_theta_W : g.e_theta_W;
  const Eigen::Vector3d& el = g.has_ref ? g.ref_e_lat_W : g.e_lat_W;
  Eigen::Vector3d et = et0 - et0.dot(er) * er;
  et.normalize();
  const auto ka = static_cast<std::size_t>(a);
  grp_begin_[ka] = static_cast<int>(groups.size());  // in a block: until it joins
  // The wedge from a's ray (angle 0) to its successor's (dtheta), in g's frame.
  const double lo = is_a ? 0.0 : -dtheta_, hi = is_a ? dtheta_ : 0.0;
  const double cl = std::cos(lo), sl = std::sin(lo), ch = std::cos(hi), sh = std::sin(hi);
  const double cell = grid_.cell_m(), half_l = 0.5 * h_l_;
  // Bounding box of the wedge and strip between the heights where the columns are
  // tested (around the undisturbed surface, which may slope on a heightfield).
  const double zh = (g.origin_W + g.t_hit_m * g.e_r_W).z();  // the surface near the ray
  const double pad = 2.0 * cell + h_c_;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const double ang : {lo, 0.5 * (lo + hi), hi}) {
    const Eigen::Vector3d d = std::cos(ang) * er + std::sin(ang) * et;
    for (int b = -1; b <= 1; b += 2) {
      const Eigen::Vector3d base = O + (b * (half_l + cell)) * el;
      for (const double zz : {zh + pad, zh - pad}) {
        const double t =
            d.z() < -1e-6 ? std::clamp((zz - base.z()) / d.z(), 0.0, 2.0 * r_ref_) : r_ref_;
        const Eigen::Vector3d q = base + t * d;
        x0 = std::min(x0, q.x());
        x1 = std::max(x1, q.x());
        y0 = std::min(y0, q.y());
        y1 = std::max(y1, q.y());
      }
    }
  }
  const long ix0 = grid_.cell_x(x0) - 1, ix1 = grid_.cell_x(x1) + 1;
  const long iy0 = grid_.cell_y(y0) - 1, iy1 = grid_.cell_y(y1) + 1;
  grid_.fill_patch(blk.patch, ix0, iy0, ix1, iy1);
  const terrain::SoilParams& soil = grid_.params();
  const double y_lo = grid_.cell_center_y(iy0), y_hi = grid_.cell_center_y(iy1);
  blk.z_row.resize(static_cast<std::size_t>(iy1 - iy0 + 1));
  const bool level = grid_.level();
  const bool edge_neg = g.edge_neg, edge_pos = g.edge_pos;
  const double lat_lo = edge_neg ? -half_l - 0.5 * cell : -half_l;
  const double lat_hi = edge_pos ? half_l + 0.5 * cell : half_l;
  const int first_group = static_cast<int>(groups.size());
  for (long ix = ix0; ix <= ix1; ++ix) {
    const double x = grid_.cell_center_x(ix);
    // Most rows of the box lie outside the wedge (it is narrow in x): skip those whole.
    double z_lo = 1e300, z_hi = -1e300;
    for (long iy = iy0; iy <= iy1; ++iy) {
      const double z0 = grid_.surface0_m(x, grid_.cell_center_y(iy));
      blk.z_row[static_cast<std::size_t>(iy - iy0)] = z0;
      z_lo = std::min(z_lo, z0);
      z_hi = std::max(z_hi, z0);
      if (level) break;  // one height serves the whole row
    }
    if (!row_meets_wedge(x - O.x(), y_lo, y_hi, z_lo, z_hi, O, er, et, cl, sl, ch, sh)) continue;
    for (long iy = iy0; iy <= iy1; ++iy) {
      const double y = grid_.cell_center_y(iy);
      const double z0 = blk.z_row[level ? 0 : static_cast<std::size_t>(iy - iy0)];
      // Wedge test at the column's undisturbed point: the same point for every span, so
      // the spans and strips partition the columns.
      const Eigen::Vector3d d = Eigen::Vector3d(x, y, z0) - O;
      const double ar = d.dot(er), at = d.dot(et), al = d.dot(el);
      if (!(at * cl - ar * sl >= 0.0) || !(at * ch - ar * sh < 0.0)) continue;
      // Inside the strip by the centre rule; at a tread edge by the covered fraction.
      if (!(al >= lat_lo) || !(al < lat_hi)) continue;
      double wl = cell;
      if (edge_neg) wl -= std::max(0.0, -half_l - (al - 0.5 * cell));
      if (edge_pos) wl -= std::max(0.0, al + 0.5 * cell - half_l);
      if (!(wl > 0.0)) continue;
      const double area = cell * std::min(wl, cell);
      // Weight of a: linear in the angle from a's ray to the successor's.
      const double phi = std::atan2(at, ar) - lo;
      const double w_a = std::clamp(1.0 - phi / dtheta_, 0.0, 1.0);
      terrain::SoilCell* c = blk.patch.find(ix, iy);
      const double sp = c ? static_cast<double>(c->plastic_sinkage_m) : 0.0;
      const double j = c ? static_cast<double>(c->shear_disp_m) : 0.0;
      // Merge with the last group only (the previous column of the same row across the
      // tread, where a level tread repeats the height and weight): constant cost per
      // column. The planes' lateral slope (camber) separates the columns' heights.
      Group* last = static_cast<int>(groups.size()) > first_group ? &groups.back() : nullptr;
      if (last && last->x_m == x && std::abs(last->z0_m - z0) <= 1e-12 &&
          std::abs(last->w_a - w_a) <= 1e-12 && std::abs(sy_[e] * (y - last->y_m)) <= 1e-12 &&
          last->s_plastic_m == sp && last->j_m == j) {
        last->area_m2 += area;
      } else {
        groups.push_back(
            {z0, x, y, w_a, sp, j, area,
             terrain::elastic_limit_m(sp, c ? static_cast<double>(c->max_sinkage_m) : 0.0, k_,
                                      soil.n, soil.elastic_k_Pa_per_m),
             static_cast<int>(columns.size()), 0});
      }
      columns.push_back({ix, iy, c, area});
      ++groups.back().col_count;
    }
  }
  grp_count_[ka] = static_cast<int>(groups.size()) - grp_begin_[ka];
}

void SoilContact::build_spans(const parallel::Team& t) {
  const long n = static_cast<long>(queue_.size()), nb = queued_span_blocks();
  if (nb == 0) return;
  if (t.size == 1) {
    // One thread: the blocks one after another straight into the span arrays (what the
    // blocks' placement below gives, without the copy).
    for (const SpanTask& task : queue_)
      build_span(task.a, *task.g, groups_, columns_, span_blocks_[0]);
    queue_.clear();
    return;
  }
  for (long b = t.lo(nb); b < t.hi(nb); ++b) {
    SpanBlock& blk = span_blocks_[static_cast<std::size_t>(b)];
    blk.groups.clear();
    blk.columns.clear();
    const long q1 = std::min(n, (b + 1) * kSpanBlock);
    for (long q = b * kSpanBlock; q < q1; ++q) {
      const SpanTask& task = queue_[static_cast<std::size_t>(q)];
      build_span(task.a, *task.g, blk.groups, blk.columns, blk);
    }
  }
  t.barrier();
  if (t.leader()) {
    // The blocks' places in queue order; each span's first group from its block's.
    std::size_t ng = groups_.size(), nc = columns_.size();
    for (long b = 0; b < nb; ++b) {
      SpanBlock& blk = span_blocks_[static_cast<std::size_t>(b)];
      blk.group_at = ng;
      blk.column_at = nc;
      ng += blk.groups.size();
      nc += blk.columns.size();
      const long q1 = std::min(n, (b + 1) * kSpanBlock);
      for (long q = b * kSpanBlock; q < q1; ++q)
        grp_begin_[static_cast<std::size_t>(queue_[static_cast<std::size_t>(q)].a)] +=
            static_cast<int>(blk.group_at);
    }
    groups_.resize(ng);
    columns_.resize(nc);
    queue_.clear();
  }
  t.barrier();
  for (long b = t.lo(nb); b < t.hi(nb); ++b) {
    const SpanBlock& blk = span_blocks_[static_cast<std::size_t>(b)];
    auto gout = groups_.begin() + static_cast<long>(blk.group_at);
    for (Group gr : blk.groups) {
      gr.col_begin += static_cast<int>(blk.column_at);
      *gout++ = gr;
    }
    std::copy(blk.columns.begin(), blk.columns.end(),
              columns_.begin() + static_cast<long>(blk.column_at));
  }
}

}  // namespace bt::beamtire

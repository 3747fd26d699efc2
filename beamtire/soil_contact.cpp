#include "beamtire/soil_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "terrain/soil_law.h"

namespace bt::beamtire {

namespace {
constexpr double kMinFlatness = 0.2;  // |e_r,z| below which a ray does not bear on columns

// Whether a row of columns (x fixed, y in [y_lo, y_hi], undisturbed heights in
// [z_lo, z_hi]) can hold a point of the sector seen from O along er, et: ar > 0 and
// -ar tan_half <= at < ar tan_half somewhere. ar and at are linear in (y, z), so their
// extremes over the rectangle are at its corners; the margin (far above round-off, far
// below a cell) keeps every row the per-column test could accept.
bool row_meets_sector(double dx, double y_lo, double y_hi, double z_lo, double z_hi,
                      const Eigen::Vector3d& O, const Eigen::Vector3d& er,
                      const Eigen::Vector3d& et, double tan_half) {
  constexpr double kMargin_m = 1e-9;
  double ar_max = -1e300, lo_max = -1e300, hi_min = 1e300;
  for (const double y : {y_lo, y_hi}) {
    for (const double z : {z_lo, z_hi}) {
      const Eigen::Vector3d d(dx, y - O.y(), z - O.z());
      const double ar = d.dot(er), at = d.dot(et);
      ar_max = std::max(ar_max, ar);
      lo_max = std::max(lo_max, at + ar * tan_half);
      hi_min = std::min(hi_min, at - ar * tan_half);
    }
  }
  return ar_max > -kMargin_m && lo_max >= -kMargin_m && hi_min < kMargin_m;
}
}  // namespace

SoilContact::SoilContact(const BeamTyreParams& p, terrain::SoilGrid& grid)
    : p_(p), grid_(grid), r_ref_(p.r_ref_m), h_c_(p.h_circ_m()), h_l_(p.h_lat_m()) {
  cell_area_ = grid_.cell_m() * grid_.cell_m();
  tan_half_ = std::tan(std::numbers::pi / p.n_circ);
  tan_phi_ = std::tan(grid_.params().friction_angle_deg * std::numbers::pi / 180.0);
  b_m_ = p.width_m;
  k_ = grid_.params().bekker_k(b_m_);
  const auto n = static_cast<std::size_t>(p.element_count());
  h0_.assign(n, 0.0);
  hu_.assign(n, 0.0);
  sx_.assign(n, 0.0);
  sy_.assign(n, 0.0);
  rx_.assign(n, 0.0);
  ry_.assign(n, 0.0);
  erz_.assign(n, 0.0);
  pd_.assign(n, 0.0);
  vt_.assign(n, 0.0);
  grp_begin_.assign(n, 0);
  grp_count_.assign(n, 0);
  col_begin_.assign(n, 0);
  col_count_.assign(n, 0);
  u_commit_.assign(n, 0.0);
  memo_u_.assign(n, std::numeric_limits<double>::quiet_NaN());
  memo_g_.assign(n, 0.0);
  memo_dg_.assign(n, 0.0);
  was_contact_.assign(n, 0);
  built_epoch_.assign(n, 0u);
  committed_list_.reserve(n);
  cands_.reserve(n);
}

std::size_t SoilContact::state_bytes() const {
  const std::size_t d = sizeof(double), i = sizeof(int);
  return (h0_.capacity() + hu_.capacity() + sx_.capacity() + sy_.capacity() + rx_.capacity() +
          ry_.capacity() + erz_.capacity() + pd_.capacity() + vt_.capacity() +
          u_commit_.capacity() + memo_u_.capacity() + memo_g_.capacity() + memo_dg_.capacity()) *
             d +
         (grp_begin_.capacity() + grp_count_.capacity() + col_begin_.capacity() +
          col_count_.capacity() + committed_list_.capacity() + cands_.capacity()) *
             i +
         was_contact_.capacity() + built_epoch_.capacity() * sizeof(std::uint32_t) +
         groups_.capacity() * sizeof(Group) + group_p_.capacity() * sizeof(GroupPressure) +
         columns_.capacity() * sizeof(Column) + loaded_.capacity() * sizeof(std::pair<long, long>) +
         loaded_cells_.capacity() * sizeof(terrain::SoilCell*) +
         updates_.capacity() * sizeof(Update);
}

void SoilContact::begin(double dt_s) {
  dt_ = dt_s;
  cands_.clear();
  // The footprints depend only on committed state, so they are kept for every
  // evaluation of a step and rebuilt after the next commit.
  if (stale_) {
    groups_.clear();
    columns_.clear();
    ++epoch_;
    stale_ = false;
  }
}

bool SoilContact::add(const SoilElementGeom& g) {
  const auto e = static_cast<std::size_t>(g.element);
  const double erz = g.e_r_W.z();
  if (!(erz <= -kMinFlatness)) return false;
  erz_[e] = erz;
  vt_[e] = g.v_t_mps;
  // Viscous pressure: resists the tip point's sinking speed (never pulls).
  pd_[e] = grid_.params().damping_Pa_s_per_m * std::max(0.0, -g.v_z_mps);
  cands_.push_back(g.element);
  memo_u_[e] = std::numeric_limits<double>::quiet_NaN();  // a new plane and viscous term
  // Footprints on the committed pose are built once per step (trial poses see a reaction
  // continuous in the pose); before the first commit every evaluation builds them on its
  // own pose.
  if (!(g.has_ref && built_epoch_[e] == epoch_)) build_footprint(g);
  // The plane through this evaluation's tip with the footprint's slope.
  const Eigen::Vector3d tip0 = g.origin_W + r_ref_ * g.e_r_W;
  h0_[e] = tip0.z() - sx_[e] * (tip0.x() - rx_[e]) - sy_[e] * (tip0.y() - ry_[e]);
  hu_[e] = erz - sx_[e] * g.e_r_W.x() - sy_[e] * g.e_r_W.y();
  return true;
}

void SoilContact::build_footprint(const SoilElementGeom& g) {
  const auto e = static_cast<std::size_t>(g.element);
  const Eigen::Vector3d& O = g.has_ref ? g.ref_origin_W : g.origin_W;
  const Eigen::Vector3d& er = g.has_ref ? g.ref_e_r_W : g.e_r_W;
  const Eigen::Vector3d& et0 = g.has_ref ? g.ref_e_theta_W : g.e_theta_W;
  Eigen::Vector3d et = et0 - et0.dot(er) * er;
  et.normalize();
  const Eigen::Vector3d& el = g.has_ref ? g.ref_e_lat_W : g.e_lat_W;
  if (!(er.z() < -1e-3)) {  // at the committed pose this ray did not face the ground
    built_epoch_[e] = epoch_;
    grp_begin_[e] = grp_count_[e] = 0;
    col_begin_[e] = col_count_[e] = 0;
    sx_[e] = sy_[e] = 0.0;
    rx_[e] = ry_[e] = 0.0;
    return;
  }
  const double cell = grid_.cell_m(), half_l = 0.5 * h_l_;
  sx_[e] = -er.x() / er.z();
  sy_[e] = -er.y() / er.z();
  rx_[e] = O.x();
  ry_[e] = O.y();
  built_epoch_[e] = epoch_;
  grp_begin_[e] = static_cast<int>(groups_.size());
  col_begin_[e] = static_cast<int>(columns_.size());
  // Bounding box of the sector and strip between the heights where the owners are
  // tested (around the undisturbed surface, which may slope on a heightfield).
  const double zh = (g.origin_W + g.t_hit_m * g.e_r_W).z();  // the surface near the sector
  const double pad = 2.0 * cell + h_c_;
  const double cosh = 1.0 / std::sqrt(1.0 + tan_half_ * tan_half_), sinh = tan_half_ * cosh;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (int a = -1; a <= 1; a += 2) {
    const Eigen::Vector3d d = cosh * er + (a * sinh) * et;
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
  grid_.fill_patch(patch_, ix0, iy0, ix1, iy1);
  const terrain::SoilParams& soil = grid_.params();
  const double y_lo = grid_.cell_center_y(iy0), y_hi = grid_.cell_center_y(iy1);
  z_row_.resize(static_cast<std::size_t>(iy1 - iy0 + 1));
  const bool level = grid_.level();
  for (long ix = ix0; ix <= ix1; ++ix) {
    const double x = grid_.cell_center_x(ix);
    // Most rows of the box lie outside the sector (it is narrow in x): skip those whole.
    double z_lo = 1e300, z_hi = -1e300;
    for (long iy = iy0; iy <= iy1; ++iy) {
      const double z0 = grid_.surface0_m(x, grid_.cell_center_y(iy));
      z_row_[static_cast<std::size_t>(iy - iy0)] = z0;
      z_lo = std::min(z_lo, z0);
      z_hi = std::max(z_hi, z0);
      if (level) break;  // one height serves the whole row
    }
    if (!row_meets_sector(x - O.x(), y_lo, y_hi, z_lo, z_hi, O, er, et, tan_half_)) continue;
    for (long iy = iy0; iy <= iy1; ++iy) {
      const double y = grid_.cell_center_y(iy);
      const double z0 = z_row_[level ? 0 : static_cast<std::size_t>(iy - iy0)];
      // Owner test at the column's undisturbed point: the same point for every element,
      // so the sectors and strips partition the columns.
      const Eigen::Vector3d d = Eigen::Vector3d(x, y, z0) - O;
      const double ar = d.dot(er), at = d.dot(et), al = d.dot(el);
      if (!(ar > 0.0) || !(at >= -ar * tan_half_) || !(at < ar * tan_half_)) continue;
      // Inside the strip by the centre rule; at a tread edge by the covered fraction.
      const double lo = g.edge_neg ? -half_l - 0.5 * cell : -half_l;
      const double hi = g.edge_pos ? half_l + 0.5 * cell : half_l;
      if (!(al >= lo) || !(al < hi)) continue;
      double w = cell;
      if (g.edge_neg) w -= std::max(0.0, -half_l - (al - 0.5 * cell));
      if (g.edge_pos) w -= std::max(0.0, al + 0.5 * cell - half_l);
      if (!(w > 0.0)) continue;
      const double area = cell * std::min(w, cell);
      const double z0_rel = z0 - sx_[e] * (x - rx_[e]) - sy_[e] * (y - ry_[e]);
      terrain::SoilCell* c = patch_.find(ix, iy);
      const double sp = c ? static_cast<double>(c->plastic_sinkage_m) : 0.0;
      const double j = c ? static_cast<double>(c->shear_disp_m) : 0.0;
      // Merge with the last group only (the previous column of the same row across the
      // tread, where a level tread repeats the height): constant cost per column.
      if (static_cast<int>(groups_.size()) > grp_begin_[e] &&
          std::abs(groups_.back().z0_rel_m - z0_rel) <= 1e-12 && groups_.back().s_plastic_m == sp &&
          groups_.back().j_m == j) {
        groups_.back().area_m2 += area;
      } else {
        groups_.push_back(
            {z0_rel, sp, j, area,
             terrain::elastic_limit_m(sp, c ? static_cast<double>(c->max_sinkage_m) : 0.0, k_,
                                      soil.n, soil.elastic_k_Pa_per_m)});
      }
      columns_.push_back({ix, iy, z0_rel, c, static_cast<int>(groups_.size()) - 1});
    }
  }
  grp_count_[e] = static_cast<int>(groups_.size()) - grp_begin_[e];
  group_p_.resize(groups_.size());
  col_count_[e] = static_cast<int>(columns_.size()) - col_begin_[e];
}

double SoilContact::reaction(int e, double u_m, double& dg_du) const {
  const auto k = static_cast<std::size_t>(e);
  if (u_m == memo_u_[k]) {
    dg_du = memo_dg_[k];
    return memo_g_[k];
  }
  const double erz = erz_[k];
  const double z = plane_height_m(e, u_m);
  const terrain::SoilParams& sp = grid_.params();
  double N = 0.0, dN = 0.0;
  const auto g0 = static_cast<std::size_t>(grp_begin_[k]);
  const auto g1 = g0 + static_cast<std::size_t>(grp_count_[k]);
  for (std::size_t g = g0; g < g1; ++g) {
    const Group& gr = groups_[g];
    const double s = gr.z0_rel_m - z;
    const terrain::ColumnPressure c = terrain::column_pressure_fast(
        s, gr.s_plastic_m, gr.s_elastic_m, k_, sp.n, sp.elastic_k_Pa_per_m);
    group_p_[g] = {c.p_Pa, c.plastic};
    if (!(c.p_Pa > 0.0)) continue;
    // The viscous part builds up over the column's elastic compression: no jump at
    // first touch, so the reaction stays continuous and monotone in u.
    const double ve = sp.elastic_k_Pa_per_m * (s - gr.s_plastic_m);
    const bool ramp = ve < pd_[k];
    N += gr.area_m2 * (c.p_Pa + (ramp ? ve : pd_[k]));
    dN += gr.area_m2 * (c.dp_ds + (ramp ? sp.elastic_k_Pa_per_m : 0.0));
  }
  // s = Z - H(u): ds/du = -dH/du.
  dg_du = erz * hu_[k] * dN;
  memo_u_[k] = u_m;
  memo_g_[k] = -erz * N;
  memo_dg_[k] = dg_du;
  return -erz * N;
}

SoilContact::ElementState SoilContact::state(int e, double u_m) const {
  ElementState st;
  const auto k = static_cast<std::size_t>(e);
  const double z = plane_height_m(e, u_m);
  const terrain::SoilParams& sp = grid_.params();
  const auto g0 = static_cast<std::size_t>(grp_begin_[k]);
  const auto g1 = g0 + static_cast<std::size_t>(grp_count_[k]);
  const double dj = vt_[k] * dt_, invK = 1.0 / sp.janosi_k_m;
  double s_all = 0.0, a_all = 0.0, s_on = 0.0, j_on = 0.0, mob_dp = 0.0, dp_sum = 0.0;
  for (std::size_t g = g0; g < g1; ++g) {
    const Group& gr = groups_[g];
    const double s = gr.z0_rel_m - z;
    s_all += gr.area_m2 * s;
    a_all += gr.area_m2;
    const terrain::ColumnPressure c = terrain::column_pressure_fast(
        s, gr.s_plastic_m, gr.s_elastic_m, k_, sp.n, sp.elastic_k_Pa_per_m);
    if (!(c.p_Pa > 0.0)) continue;
    const double ve = sp.elastic_k_Pa_per_m * (s - gr.s_plastic_m);
    const bool ramp = ve < pd_[k];
    const double p = c.p_Pa + (ramp ? ve : pd_[k]);
    const double dp = c.dp_ds + (ramp ? sp.elastic_k_Pa_per_m : 0.0);
    st.normal_N += gr.area_m2 * p;
    st.dN_ds += gr.area_m2 * dp;
    if (!ramp) st.loaded_area_m2 += gr.area_m2;
    st.contact_area_m2 += gr.area_m2;
    // Janosi-Hanamoto on this column with its own j.
    const double j = gr.j_m + dj, ex = std::exp(-j * invK);
    const double strength = gr.area_m2 * (sp.cohesion_Pa + p * tan_phi_);
    st.shear_limit_N += strength * (1.0 - ex);
    st.shear_dlimit_dj += strength * ex * invK;
    mob_dp += gr.area_m2 * dp * (1.0 - ex);
    dp_sum += gr.area_m2 * dp;
    s_on += gr.area_m2 * s;
    j_on += gr.area_m2 * j;
  }
  const double a_on = st.contact_area_m2;
  st.sinkage_m = a_on > 0.0 ? s_on / a_on : (a_all > 0.0 ? s_all / a_all : 0.0);
  st.pressure_Pa = a_all > 0.0 ? st.normal_N / a_all : 0.0;
  st.shear_disp_m = a_on > 0.0 ? j_on / a_on : dj;
  // dN spreads over the columns by their stiffness, so the limit's slope weights their
  // mobilisation by dp/ds.
  st.shear_dlimit_dN =
      tan_phi_ * (dp_sum > 0.0 ? mob_dp / dp_sum : 1.0 - std::exp(-st.shear_disp_m * invK));
  return st;
}

void SoilContact::commit(const std::vector<int>& contact, const double* u_r, double patch_b_m) {
  const terrain::SoilParams& sp = grid_.params();
  updates_.clear();
  stale_ = true;
  // Every loaded column of the contact elements: its new plastic level and j. A column
  // has one owner, so its update comes from one tread height (no averaging).
  for (int e : contact) {
    const auto k = static_cast<std::size_t>(e);
    u_commit_[k] = u_r[k];
    const double z = plane_height_m(e, u_r[k]);
    const double dj = vt_[k] * dt_;
    // The solve's last reaction of this element was at this u: its groups' pressures
    // serve the columns at the group's own height (the same s and s_p, bit for bit).
    const bool at_memo = u_r[k] == memo_u_[k];
    const auto c0 = static_cast<std::size_t>(col_begin_[k]);
    const auto c1 = c0 + static_cast<std::size_t>(col_count_[k]);
    for (std::size_t q = c0; q < c1; ++q) {
      const Column& col = columns_[q];
      const double s = col.z0_rel_m - z;
      terrain::SoilCell* cell = col.cell;
      const double splast = cell ? static_cast<double>(cell->plastic_sinkage_m) : 0.0;
      const auto gi = static_cast<std::size_t>(col.group);
      terrain::ColumnPressure c;
      if (at_memo && col.z0_rel_m == groups_[gi].z0_rel_m) {
        c.p_Pa = group_p_[gi].p_Pa;
        c.plastic = group_p_[gi].plastic;
      } else {
        c = terrain::column_pressure_fast(s, splast, groups_[gi].s_elastic_m, k_, sp.n,
                                          sp.elastic_k_Pa_per_m);
      }
      if (!(c.p_Pa > 0.0)) continue;
      const double target =
          c.plastic ? terrain::plastic_sinkage_after(s, c.p_Pa, sp.elastic_k_Pa_per_m) : splast;
      const double j = (cell ? static_cast<double>(cell->shear_disp_m) : 0.0) + dj;
      updates_.push_back({col.ix, col.iy, cell, target, s, c.p_Pa, j});
    }
  }
  // The soil state changes below: no reaction of this step holds after it.
  std::fill(memo_u_.begin(), memo_u_.end(), std::numeric_limits<double>::quiet_NaN());
  // Reset rule: a column unloaded at this step forgets its shear displacement.
  for (terrain::SoilCell* cell : loaded_cells_) cell->shear_disp_m = 0.0f;
  if (sp.bulldozing) released_.swap(loaded_);  // the previous contact (erosion seeds)
  loaded_.clear();
  loaded_cells_.clear();
  double displaced_m = 0.0;  // sum of the plastic sinkage increments (bulldozing)
  for (const Update& u : updates_) {
    terrain::SoilCell& cell = u.cell ? *u.cell : grid_.touch(u.ix, u.iy);
    const float sp_old = cell.plastic_sinkage_m;
    cell.plastic_sinkage_m = std::max(cell.plastic_sinkage_m, static_cast<float>(u.target_m));
    displaced_m += static_cast<double>(cell.plastic_sinkage_m) - static_cast<double>(sp_old);
    cell.max_sinkage_m = std::max(cell.max_sinkage_m, static_cast<float>(u.s_m));
    cell.max_pressure_Pa = std::max(cell.max_pressure_Pa, static_cast<float>(u.p_Pa));
    cell.shear_disp_m = std::max(cell.shear_disp_m, static_cast<float>(u.j_m));
    loaded_.emplace_back(u.ix, u.iy);
    loaded_cells_.push_back(&cell);
  }
  // The soil pressed out of the rut is heaped around the contact (loaded_ lists the
  // contact columns, each once: one owner per column).
  if (sp.bulldozing) bulldozer_.apply(grid_, loaded_, released_, displaced_m * cell_area_);
  updates_.clear();
  for (int e : committed_list_) was_contact_[static_cast<std::size_t>(e)] = 0;
  committed_list_.clear();
  for (int e : contact) {
    was_contact_[static_cast<std::size_t>(e)] = 1;
    committed_list_.push_back(e);
  }
  if (!contact.empty() && patch_b_m > 0.0) {
    b_m_ = std::clamp(patch_b_m, std::min(h_c_, h_l_), p_.width_m);
    k_ = sp.bekker_k(b_m_);
  }
}

}  // namespace bt::beamtire

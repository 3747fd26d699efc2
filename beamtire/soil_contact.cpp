#include "beamtire/soil_contact.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "terrain/soil_law.h"

namespace bt::beamtire {

namespace {
constexpr int kMaxSamples = 16;       // per footprint side
constexpr double kMinFlatness = 0.2;  // |e_r,z| below which a ray does not bear on columns
}  // namespace

SoilContact::SoilContact(const BeamTyreParams& p, terrain::SoilGrid& grid)
    : p_(p), grid_(grid), r_ref_(p.r_ref_m), h_c_(p.h_circ_m()), h_l_(p.h_lat_m()) {
  area_ = h_c_ * h_l_;
  const double cell = grid_.cell_m();
  m_c_ = std::clamp(static_cast<int>(std::ceil(h_c_ / cell - 1e-9)), 1, kMaxSamples);
  m_l_ = std::clamp(static_cast<int>(std::ceil(h_l_ / cell - 1e-9)), 1, kMaxSamples);
  tan_phi_ = std::tan(grid_.params().friction_angle_deg * std::numbers::pi / 180.0);
  b_m_ = p.width_m;
  k_ = grid_.params().bekker_k(b_m_);
  const auto n = static_cast<std::size_t>(p.element_count());
  oz_.assign(n, 0.0);
  erz_.assign(n, 0.0);
  pd_.assign(n, 0.0);
  vt_.assign(n, 0.0);
  grp_begin_.assign(n, 0);
  grp_count_.assign(n, 0);
  smp_begin_.assign(n, 0);
  j_commit_.assign(n, 0.0);
  cx_commit_.assign(n, 0.0);
  cy_commit_.assign(n, 0.0);
  tip_xy_.assign(n, Eigen::Vector2d::Zero());
  dir_xy_.assign(n, Eigen::Vector2d::Zero());
  was_contact_.assign(n, 0);
  built_epoch_.assign(n, 0u);
  committed_list_.reserve(n);
  cands_.reserve(n);
}

std::size_t SoilContact::state_bytes() const {
  const std::size_t d = sizeof(double), i = sizeof(int);
  return (oz_.capacity() + erz_.capacity() + pd_.capacity() + vt_.capacity() +
          j_commit_.capacity() + cx_commit_.capacity() + cy_commit_.capacity() +
          2 * tip_xy_.capacity() + 2 * dir_xy_.capacity()) *
             d +
         (grp_begin_.capacity() + grp_count_.capacity() + smp_begin_.capacity() +
          committed_list_.capacity() + cands_.capacity()) *
             i +
         was_contact_.capacity() + groups_.capacity() * sizeof(Group) +
         samples_.capacity() * sizeof(Sample);
}

void SoilContact::begin(double dt_s) {
  dt_ = dt_s;
  cands_.clear();
  // The footprints of continuing elements depend only on committed state, so they are
  // kept for every evaluation of a step and rebuilt after the next commit.
  if (stale_) {
    groups_.clear();
    samples_.clear();
    ++epoch_;
    stale_ = false;
  }
}

bool SoilContact::add(const SoilElementGeom& g) {
  const auto e = static_cast<std::size_t>(g.element);
  const double erz = g.e_r_W.z();
  if (!(erz <= -kMinFlatness)) return false;
  // Footprint centre: the committed tip distance along this ray for an element that
  // stays in contact, else where the ray meets the undisturbed surface.
  // A continuing element keeps its committed footprint centre for the whole step (its
  // ground point moves only when committed), so trial states see a reaction that is
  // continuous in the rim pose.
  oz_[e] = g.origin_W.z();
  tip_xy_[e] = g.origin_W.head<2>();
  dir_xy_[e] = g.e_r_W.head<2>();
  erz_[e] = erz;
  vt_[e] = g.v_t_mps;
  // Viscous pressure: resists the rim point's sinking speed (never pulls).
  pd_[e] = grid_.params().damping_Pa_s_per_m * std::max(0.0, -g.v_z_mps);
  cands_.push_back(g.element);
  // A continuing element's footprint (committed centre, axes of the step's first
  // evaluation) is already built for this step.
  if (was_contact_[e] && built_epoch_[e] == epoch_) return true;
  Eigen::Vector2d c = (g.origin_W + g.t_hit_m * g.e_r_W).head<2>();
  if (was_contact_[e]) c = Eigen::Vector2d(cx_commit_[e], cy_commit_[e]);
  Eigen::Vector2d ac(g.e_theta_W.x(), g.e_theta_W.y());
  if (ac.norm() < 1e-9) ac = Eigen::Vector2d(1.0, 0.0);
  ac.normalize();
  const Eigen::Vector2d al(-ac.y(), ac.x());
  built_epoch_[e] = epoch_;
  grp_begin_[e] = static_cast<int>(groups_.size());
  smp_begin_[e] = static_cast<int>(samples_.size());
  const double w = area_ / (m_c_ * m_l_);
  for (int a = 0; a < m_c_; ++a) {
    for (int b = 0; b < m_l_; ++b) {
      const double fa = ((a + 0.5) / m_c_ - 0.5) * h_c_, fb = ((b + 0.5) / m_l_ - 0.5) * h_l_;
      const double x = c.x() + fa * ac.x() + fb * al.x();
      const double y = c.y() + fa * ac.y() + fb * al.y();
      const long ix = grid_.cell_x(x), iy = grid_.cell_y(y);
      const double z0 = grid_.surface0_m(x, y);
      samples_.push_back({ix, iy, z0});
      const double sp = grid_.plastic_sinkage_m(ix, iy);
      bool merged = false;
      for (std::size_t k = static_cast<std::size_t>(grp_begin_[e]); k < groups_.size(); ++k) {
        if (groups_[k].z0_m == z0 && groups_[k].s_plastic_m == sp) {
          groups_[k].area_m2 += w;
          merged = true;
          break;
        }
      }
      if (!merged) groups_.push_back({z0, sp, w});
    }
  }
  grp_count_[e] = static_cast<int>(groups_.size()) - grp_begin_[e];
  return true;
}

double SoilContact::reaction(int e, double u_m, double& dg_du) const {
  const auto k = static_cast<std::size_t>(e);
  const double erz = erz_[k];
  const double z = oz_[k] + (r_ref_ + u_m) * erz;
  const terrain::SoilParams& sp = grid_.params();
  double N = 0.0, dN = 0.0;
  const auto g0 = static_cast<std::size_t>(grp_begin_[k]);
  const auto g1 = g0 + static_cast<std::size_t>(grp_count_[k]);
  for (std::size_t g = g0; g < g1; ++g) {
    const Group& gr = groups_[g];
    const terrain::ColumnPressure c =
        terrain::column_pressure(gr.z0_m - z, gr.s_plastic_m, k_, sp.n, sp.elastic_k_Pa_per_m);
    if (!(c.p_Pa > 0.0)) continue;
    // The viscous part builds up over the column's elastic compression: no jump at
    // first touch, so the reaction stays continuous and monotone in u.
    const double ve = sp.elastic_k_Pa_per_m * (gr.z0_m - z - gr.s_plastic_m);
    const bool ramp = ve < pd_[k];
    N += gr.area_m2 * (c.p_Pa + (ramp ? ve : pd_[k]));
    dN += gr.area_m2 * (c.dp_ds + (ramp ? sp.elastic_k_Pa_per_m : 0.0));
  }
  // s = z0 - z(u): ds/du = -e_r,z.
  dg_du = erz * erz * dN;
  return -erz * N;
}

SoilContact::ElementState SoilContact::state(int e, double u_m) const {
  ElementState st;
  const auto k = static_cast<std::size_t>(e);
  const double z = oz_[k] + (r_ref_ + u_m) * erz_[k];
  const terrain::SoilParams& sp = grid_.params();
  const auto g0 = static_cast<std::size_t>(grp_begin_[k]);
  const auto g1 = g0 + static_cast<std::size_t>(grp_count_[k]);
  double smean = 0.0, wsum = 0.0;
  for (std::size_t g = g0; g < g1; ++g) {
    const Group& gr = groups_[g];
    const double s = gr.z0_m - z;
    smean += gr.area_m2 * s;
    wsum += gr.area_m2;
    const terrain::ColumnPressure c =
        terrain::column_pressure(s, gr.s_plastic_m, k_, sp.n, sp.elastic_k_Pa_per_m);
    if (!(c.p_Pa > 0.0)) continue;
    const double ve = sp.elastic_k_Pa_per_m * (s - gr.s_plastic_m);
    const bool ramp = ve < pd_[k];
    st.normal_N += gr.area_m2 * (c.p_Pa + (ramp ? ve : pd_[k]));
    st.dN_ds += gr.area_m2 * (c.dp_ds + (ramp ? sp.elastic_k_Pa_per_m : 0.0));
    if (!ramp) st.loaded_area_m2 += gr.area_m2;
    st.contact_area_m2 += gr.area_m2;
  }
  st.sinkage_m = wsum > 0.0 ? smean / wsum : 0.0;
  st.pressure_Pa = st.normal_N / area_;
  st.shear_disp_m = (was_contact_[k] ? j_commit_[k] : 0.0) + vt_[k] * dt_;
  const double mob = 1.0 - std::exp(-st.shear_disp_m / sp.janosi_k_m);
  st.shear_limit_N = (sp.cohesion_Pa * st.contact_area_m2 + st.normal_N * tan_phi_) * mob;
  st.shear_dlimit_dN = tan_phi_ * mob;
  st.shear_dlimit_dj = (sp.cohesion_Pa * st.contact_area_m2 + st.normal_N * tan_phi_) *
                       std::exp(-st.shear_disp_m / sp.janosi_k_m) / sp.janosi_k_m;
  return st;
}

void SoilContact::apply_update(long ix, long iy, const ColumnUpdate& c) {
  terrain::SoilCell& cell = grid_.touch(ix, iy);
  const auto mean = static_cast<float>(c.target_sum_m / static_cast<double>(c.count));
  cell.plastic_sinkage_m = std::max(cell.plastic_sinkage_m, mean);
  cell.max_sinkage_m = std::max(cell.max_sinkage_m, static_cast<float>(c.s_max_m));
  cell.max_pressure_Pa = std::max(cell.max_pressure_Pa, static_cast<float>(c.p_max_Pa));
}

void SoilContact::commit(const std::vector<int>& contact, const double* u_r, double patch_b_m) {
  const terrain::SoilParams& sp = grid_.params();
  updates_.clear();
  stale_ = true;
  // Shear displacement and tip distance of the elements still in contact; everyone
  // else starts afresh when next loaded.
  for (int e : contact) {
    const auto k = static_cast<std::size_t>(e);
    const ElementState st = state(e, u_r[k]);
    j_commit_[k] = st.shear_disp_m;
    const Eigen::Vector2d tip = tip_xy_[k] + (r_ref_ + u_r[k]) * dir_xy_[k];
    cx_commit_[k] = tip.x();
    cy_commit_[k] = tip.y();
    // Column updates: each sample of the footprint.
    const double z = tip_height_m(e, u_r[k]);
    const auto s0 = static_cast<std::size_t>(smp_begin_[k]);
    const auto s1 = s0 + static_cast<std::size_t>(m_c_ * m_l_);
    for (std::size_t q = s0; q < s1; ++q) {
      const Sample& smp = samples_[q];
      const double s = smp.z0_m - z;
      const double splast = grid_.plastic_sinkage_m(smp.ix, smp.iy);
      const terrain::ColumnPressure c =
          terrain::column_pressure(s, splast, k_, sp.n, sp.elastic_k_Pa_per_m);
      if (!(c.p_Pa > 0.0)) continue;
      const double target =
          c.plastic ? terrain::plastic_sinkage_after(s, c.p_Pa, sp.elastic_k_Pa_per_m) : splast;
      updates_.push_back({smp.ix, smp.iy, target, s, c.p_Pa});
    }
  }
  // A column loaded by several samples (cells larger than elements) takes the mean of
  // their plastic levels: the deepest alone would leave its shallower neighbours
  // unsupported. Columns are updated after all samples are read (order independent),
  // in (ix, iy) order: merged on a dense box when the updates fill it well (one tyre's
  // patch), else sorted.
  long x0 = 0, x1 = -1, y0 = 0, y1 = -1;
  for (const Update& u : updates_) {
    if (x1 < x0) {
      x0 = x1 = u.ix;
      y0 = y1 = u.iy;
    }
    x0 = std::min(x0, u.ix);
    x1 = std::max(x1, u.ix);
    y0 = std::min(y0, u.iy);
    y1 = std::max(y1, u.iy);
  }
  const long nx = x1 - x0 + 1, ny = y1 - y0 + 1;
  auto merge = [](ColumnUpdate& c, const Update& u) {
    c.target_sum_m += u.target_m;
    c.s_max_m = std::max(c.s_max_m, u.s_m);
    c.p_max_Pa = std::max(c.p_max_Pa, u.p_Pa);
    ++c.count;
  };
  if (!updates_.empty() && nx * ny <= 4 * static_cast<long>(updates_.size()) + 64) {
    merged_.assign(static_cast<std::size_t>(nx * ny), ColumnUpdate{});
    for (const Update& u : updates_)
      merge(merged_[static_cast<std::size_t>((u.ix - x0) * ny + (u.iy - y0))], u);
    for (long ix = x0; ix <= x1; ++ix)
      for (long iy = y0; iy <= y1; ++iy) {
        const ColumnUpdate& c = merged_[static_cast<std::size_t>((ix - x0) * ny + (iy - y0))];
        if (c.count > 0) apply_update(ix, iy, c);
      }
  } else {
    std::sort(updates_.begin(), updates_.end(), [](const Update& a, const Update& b) {
      return a.ix != b.ix ? a.ix < b.ix : a.iy < b.iy;
    });
    for (std::size_t a = 0; a < updates_.size();) {
      ColumnUpdate c;
      std::size_t b = a;
      for (; b < updates_.size() && updates_[b].ix == updates_[a].ix &&
             updates_[b].iy == updates_[a].iy;
           ++b)
        merge(c, updates_[b]);
      apply_update(updates_[a].ix, updates_[a].iy, c);
      a = b;
    }
  }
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

#include "beamtire/soil_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "beamtire/parallel.h"
#include "terrain/soil_law.h"

namespace bt::beamtire {

namespace {
constexpr double kMinFlatness = 0.2;  // |e_r,z| below which a ray does not bear on columns
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

SoilContact::SoilContact(const BeamTyreParams& p, terrain::SoilGrid& grid)
    : p_(p),
      grid_(grid),
      r_ref_(p.r_ref_m),
      h_c_(p.h_circ_m()),
      h_l_(p.h_lat_m()),
      big_(p.element_count() >= p.parallel_min_elements) {
  cell_area_ = grid_.cell_m() * grid_.cell_m();
  dtheta_ = 2.0 * std::numbers::pi / p.n_circ;
  tan_phi_ = std::tan(grid_.params().friction_angle_deg * std::numbers::pi / 180.0);
  b_m_ = p.width_m;
  k_ = grid_.params().bekker_k(b_m_);
  const auto n = static_cast<std::size_t>(p.element_count());
  for (std::vector<double>* v :
       {&h0_, &hu_, &sx_, &sy_, &rx_, &ry_, &erz_, &pd_, &vt_, &u_commit_, &memo_g_, &memo_dg_})
    v->assign(n, 0.0);
  for (std::vector<double>* v : {&memo_u_, &memo_up_, &memo_un_}) v->assign(n, kNaN);
  grp_begin_.assign(n, 0);
  grp_count_.assign(n, 0);
  cand_flag_.assign(n, 0);
  was_contact_.assign(n, 0);
  built_epoch_.assign(n, 0u);
  span_epoch_.assign(n, 0u);
  committed_list_.reserve(n);
  cands_.reserve(n);
  spans_.reserve(n);
}

std::size_t SoilContact::state_bytes() const {
  const std::size_t d = sizeof(double), i = sizeof(int);
  return (h0_.capacity() + hu_.capacity() + sx_.capacity() + sy_.capacity() + rx_.capacity() +
          ry_.capacity() + erz_.capacity() + pd_.capacity() + vt_.capacity() +
          u_commit_.capacity() + memo_u_.capacity() + memo_up_.capacity() + memo_un_.capacity() +
          memo_g_.capacity() + memo_dg_.capacity()) *
             d +
         (grp_begin_.capacity() + grp_count_.capacity() + committed_list_.capacity() +
          cands_.capacity() + spans_.capacity()) *
             i +
         cand_flag_.capacity() + was_contact_.capacity() +
         (built_epoch_.capacity() + span_epoch_.capacity()) * sizeof(std::uint32_t) +
         groups_.capacity() * sizeof(Group) + terms_.capacity() * sizeof(GroupTerms) +
         group_p_.capacity() * sizeof(GroupPressure) + columns_.capacity() * sizeof(Column) +
         loaded_.capacity() * sizeof(std::pair<long, long>) +
         loaded_cells_.capacity() * sizeof(terrain::SoilCell*) + blocks_bytes();
}

std::size_t SoilContact::blocks_bytes() const {
  std::size_t b = queue_.capacity() * sizeof(SpanTask) +
                  span_blocks_.capacity() * sizeof(SpanBlock) +
                  updates_.capacity() * sizeof(std::vector<Update>);
  for (const SpanBlock& k : span_blocks_)
    b += k.groups.capacity() * sizeof(Group) + k.columns.capacity() * sizeof(Column) +
         k.z_row.capacity() * sizeof(double) + k.patch.bytes();
  for (const std::vector<Update>& u : updates_) b += u.capacity() * sizeof(Update);
  return b;
}

int SoilContact::prev_element(int e) const {
  const int nl = p_.n_lat, nc = p_.n_circ, i = e / nl;
  return (i == 0 ? nc - 1 : i - 1) * nl + e % nl;
}

int SoilContact::next_element(int e) const {
  const int nl = p_.n_lat, nc = p_.n_circ, i = e / nl;
  return (i + 1 == nc ? 0 : i + 1) * nl + e % nl;
}

void SoilContact::begin(double dt_s) {
  dt_ = dt_s;
  // Spans queued by a batch that failed before building them (the last of spans_): not
  // built, so listed again by this evaluation.
  for (const SpanTask& t : queue_) span_epoch_[static_cast<std::size_t>(t.a)] = 0u;
  spans_.resize(spans_.size() - queue_.size());
  queue_.clear();
  for (int e : cands_) cand_flag_[static_cast<std::size_t>(e)] = 0;
  cands_.clear();
  dirty_ = true;
  // The spans depend only on committed state, so they are kept for every evaluation of
  // a step and rebuilt after the next commit.
  if (stale_) {
    groups_.clear();
    columns_.clear();
    spans_.clear();
    ++epoch_;
    stale_ = false;
  }
}

bool SoilContact::add(const SoilElementGeom& g) {
  if (!add_element(g)) return false;
  list(g);
  build_spans(parallel::Team{});
  return true;
}

bool SoilContact::add_element(const SoilElementGeom& g) {
  const auto e = static_cast<std::size_t>(g.element);
  const double erz = g.e_r_W.z();
  if (!(erz <= -kMinFlatness)) return false;
  erz_[e] = erz;
  vt_[e] = g.v_t_mps;
  // Viscous pressure: resists the tip point's sinking speed (never pulls).
  pd_[e] = grid_.params().damping_Pa_s_per_m * std::max(0.0, -g.v_z_mps);
  // Slopes and spans on the committed pose are built once per step (trial poses see a
  // reaction continuous in the pose); before the first commit every evaluation builds
  // them on its own pose.
  if (!(g.has_ref && built_epoch_[e] == epoch_)) build_slope(g);
  // The plane through this evaluation's tip with the reference slope.
  const Eigen::Vector3d tip0 = g.origin_W + r_ref_ * g.e_r_W;
  h0_[e] = tip0.z() - sx_[e] * (tip0.x() - rx_[e]) - sy_[e] * (tip0.y() - ry_[e]);
  hu_[e] = erz - sx_[e] * g.e_r_W.x() - sy_[e] * g.e_r_W.y();
  return true;
}

void SoilContact::list(const SoilElementGeom& g) {
  cands_.push_back(g.element);
  cand_flag_[static_cast<std::size_t>(g.element)] = 1;
  dirty_ = true;
  if (!frames_span(g)) return;
  for (const int a : {g.element, prev_element(g.element)}) {
    const auto ka = static_cast<std::size_t>(a);
    if (span_epoch_[ka] == epoch_) continue;
    span_epoch_[ka] = epoch_;
    spans_.push_back(a);
    queue_.push_back({a, &g});
  }
  const auto nb = static_cast<std::size_t>(queued_span_blocks());
  if (span_blocks_.size() < nb) span_blocks_.resize(nb);
}

void SoilContact::build_slope(const SoilElementGeom& g) {
  const auto e = static_cast<std::size_t>(g.element);
  const Eigen::Vector3d& O = g.has_ref ? g.ref_origin_W : g.origin_W;
  const Eigen::Vector3d& er = g.has_ref ? g.ref_e_r_W : g.e_r_W;
  built_epoch_[e] = epoch_;
  if (!(er.z() < -1e-3)) {  // at the committed pose this ray did not face the ground
    sx_[e] = sy_[e] = rx_[e] = ry_[e] = 0.0;
    return;
  }
  sx_[e] = -er.x() / er.z();
  sy_[e] = -er.y() / er.z();
  rx_[e] = O.x();
  ry_[e] = O.y();
}

void SoilContact::prepare() const {
  for (int e : cands_) memo_u_[static_cast<std::size_t>(e)] = kNaN;  // planes may have moved
  terms_.resize(groups_.size());
  group_p_.resize(groups_.size());
  // Each span's groups are its own: the blocks write disjoint terms.
  const long nb = span_block_count();
  parallel::for_each(nb, parallel::use_team(big_, nb), parallel::Region::soil_prepare,
                     [&](long b) { prepare_block(b); });
  dirty_ = false;
}

void SoilContact::prepare_block(long b) const {
  auto offset = [&](std::size_t e, const Group& gr) {
    return h0_[e] + sx_[e] * (gr.x_m - rx_[e]) + sy_[e] * (gr.y_m - ry_[e]);
  };
  const long q1 = std::min(static_cast<long>(spans_.size()), (b + 1) * kSpanBlock);
  for (long q = b * kSpanBlock; q < q1; ++q) {
    const int a = spans_[static_cast<std::size_t>(q)];
    const auto ka = static_cast<std::size_t>(a), kb = static_cast<std::size_t>(next_element(a));
    const bool ca = cand_flag_[ka] != 0, cb = cand_flag_[kb] != 0;
    const auto g0 = static_cast<std::size_t>(grp_begin_[ka]);
    const auto g1 = g0 + static_cast<std::size_t>(grp_count_[ka]);
    for (std::size_t g = g0; g < g1; ++g) {
      const Group& gr = groups_[g];
      group_p_[g] = GroupPressure{kNaN, {}};
      // Renormalised over the elements with a plane in this evaluation.
      double wa = ca ? gr.w_a : 0.0, wb = cb ? 1.0 - gr.w_a : 0.0;
      const double sum = wa + wb;
      if (sum > 0.0) {
        wa /= sum;
        wb /= sum;
      }
      GroupTerms& t = terms_[g];
      t.w_a = wa;
      t.w_b = wb;
      t.z_m =
          gr.z0_m - (wa > 0.0 ? wa * offset(ka, gr) : 0.0) - (wb > 0.0 ? wb * offset(kb, gr) : 0.0);
      t.k_a = wa > 0.0 ? wa * hu_[ka] : 0.0;
      t.k_b = wb > 0.0 ? wb * hu_[kb] : 0.0;
    }
  }
}

template <class F>
void SoilContact::for_each_share(int e, double u_m, F&& f) const {
  for (int slot = 0; slot < 2; ++slot) {
    // Slot 0: e is the span's a (the span between e and its successor); slot 1: its b.
    const int a = slot == 0 ? e : prev_element(e);
    const auto ka = static_cast<std::size_t>(a);
    if (span_epoch_[ka] != epoch_) continue;
    const int o = slot == 0 ? next_element(e) : a;
    const double u_o = u_view_ ? u_view_[static_cast<std::size_t>(o)] : u_m;
    const auto g0 = static_cast<std::size_t>(grp_begin_[ka]);
    const auto g1 = g0 + static_cast<std::size_t>(grp_count_[ka]);
    for (std::size_t g = g0; g < g1; ++g) {
      const GroupTerms& t = terms_[g];
      const double w = slot == 0 ? t.w_a : t.w_b;
      if (!(w > 0.0)) continue;
      const double w_o = slot == 0 ? t.w_b : t.w_a;
      // The same expression from both elements (and in commit()): one s per column, bit
      // for bit, so the group's cached pressure serves either.
      const double u_a = slot == 0 ? u_m : u_o, u_b = slot == 0 ? u_o : u_m;
      const double s =
          t.z_m - (t.w_a > 0.0 ? t.k_a * u_a : 0.0) - (t.w_b > 0.0 ? t.k_b * u_b : 0.0);
      f(slot, g, w, w_o, s);
    }
  }
}

SoilContact::Share SoilContact::share_at(std::size_t g, double s_m, double pd_Pa, bool keep) const {
  const terrain::SoilParams& sp = grid_.params();
  const Group& gr = groups_[g];
  // The column law depends on s alone within a step: the span's other element often
  // asks at the same s (a column's first visit, the final reactions, the states).
  GroupPressure& gp = group_p_[g];
  terrain::ColumnPressure fresh;
  if (!(s_m == gp.s_m)) {
    fresh = terrain::column_pressure_fast(s_m, gr.s_plastic_m, gr.s_elastic_m, k_, sp.n,
                                          sp.elastic_k_Pa_per_m);
    if (keep) {
      gp.s_m = s_m;
      gp.c = fresh;
    }
  }
  const terrain::ColumnPressure& c = s_m == gp.s_m ? gp.c : fresh;
  Share sh{c.p_Pa, c.dp_ds, 0.0, 0.0, c.p_Pa > 0.0, false};
  if (!sh.on) return sh;
  // The viscous part builds up over the column's elastic compression: no jump at first
  // touch, so the reaction stays continuous and monotone in u.
  const double ve = sp.elastic_k_Pa_per_m * (s_m - gr.s_plastic_m);
  sh.ramp = ve < pd_Pa;
  sh.total_Pa = c.p_Pa + (sh.ramp ? ve : pd_Pa);
  sh.dtotal_ds = c.dp_ds + (sh.ramp ? sp.elastic_k_Pa_per_m : 0.0);
  return sh;
}

double SoilContact::reaction(int e, double u_m, double& dg_du) const {
  if (dirty_) prepare();
  const auto k = static_cast<std::size_t>(e);
  const double u_p = u_view_ ? u_view_[static_cast<std::size_t>(prev_element(e))] : u_m;
  const double u_n = u_view_ ? u_view_[static_cast<std::size_t>(next_element(e))] : u_m;
  if (u_m == memo_u_[k] && u_p == memo_up_[k] && u_n == memo_un_[k]) {
    dg_du = memo_dg_[k];
    return memo_g_[k];
  }
  const double erz = erz_[k], pd = pd_[k], hu = hu_[k];
  double N = 0.0, D = 0.0;  // D = sum W_e^2 A dp/ds
  for_each_share(e, u_m, [&](int, std::size_t g, double w, double, double s) {
    const Group& gr = groups_[g];
    const Share sh = share_at(g, s, pd);
    if (!sh.on) return;
    N += w * gr.area_m2 * sh.total_Pa;
    D += w * w * gr.area_m2 * sh.dtotal_ds;
  });
  // ds/du_e = -W_e dH/du_e.
  dg_du = erz * hu * D;
  memo_u_[k] = u_m;
  memo_up_[k] = u_p;
  memo_un_[k] = u_n;
  memo_g_[k] = -erz * N;
  memo_dg_[k] = dg_du;
  return -erz * N;
}

SoilContact::ElementState SoilContact::state(int e, double u_m) const {
  if (dirty_) prepare();
  ElementState st;
  const auto k = static_cast<std::size_t>(e);
  const terrain::SoilParams& sp = grid_.params();
  const double invK = 1.0 / sp.janosi_k_m, pd = pd_[k];
  const auto kp = static_cast<std::size_t>(prev_element(e));
  const auto kn = static_cast<std::size_t>(next_element(e));
  double s_all = 0.0, a_all = 0.0, s_on = 0.0, j_on = 0.0, mob_dp = 0.0, dp_sum = 0.0;
  for_each_share(e, u_m, [&](int slot, std::size_t g, double w, double w_o, double s) {
    const Group& gr = groups_[g];
    const double wa = w * gr.area_m2;
    s_all += wa * s;
    a_all += wa;
    const Share sh = share_at(g, s, pd, false);  // read-only: BeamTyre::soil_states' blocks
    if (!sh.on) return;
    st.normal_N += wa * sh.total_Pa;
    st.dN_ds += wa * sh.dtotal_ds;
    st.dN_ds_self += w * wa * sh.dtotal_ds;
    (slot == 0 ? st.dN_ds_next : st.dN_ds_prev) += w_o * wa * sh.dtotal_ds;
    if (!sh.ramp) st.loaded_area_m2 += wa;
    st.contact_area_m2 += wa;
    // Janosi-Hanamoto on this column with its own j, grown by the weighted slip speed.
    const double v_o = w_o > 0.0 ? vt_[slot == 0 ? kn : kp] : 0.0;
    const double j = gr.j_m + (w * vt_[k] + w_o * v_o) * dt_, ex = std::exp(-j * invK);
    const double strength = wa * (sp.cohesion_Pa + sh.total_Pa * tan_phi_);
    st.shear_limit_N += strength * (1.0 - ex);
    st.shear_dlimit_dj += strength * ex * invK;
    mob_dp += wa * sh.dtotal_ds * (1.0 - ex);
    dp_sum += wa * sh.dtotal_ds;
    s_on += wa * s;
    j_on += wa * j;
  });
  const double a_on = st.contact_area_m2;
  st.sinkage_m = a_on > 0.0 ? s_on / a_on : (a_all > 0.0 ? s_all / a_all : 0.0);
  st.pressure_Pa = a_all > 0.0 ? st.normal_N / a_all : 0.0;
  st.shear_disp_m = a_on > 0.0 ? j_on / a_on : vt_[k] * dt_;
  // dN spreads over the columns by their stiffness, so the limit's slope weights their
  // mobilisation by dp/ds.
  st.shear_dlimit_dN =
      tan_phi_ * (dp_sum > 0.0 ? mob_dp / dp_sum : 1.0 - std::exp(-st.shear_disp_m * invK));
  return st;
}

std::vector<SoilContact::ColumnShare> SoilContact::column_shares() const {
  if (dirty_) prepare();
  std::vector<ColumnShare> out;
  for (int a : spans_) {
    const auto ka = static_cast<std::size_t>(a);
    const auto g0 = static_cast<std::size_t>(grp_begin_[ka]);
    const auto g1 = g0 + static_cast<std::size_t>(grp_count_[ka]);
    for (std::size_t g = g0; g < g1; ++g) {
      const Group& gr = groups_[g];
      for (int q = gr.col_begin; q < gr.col_begin + gr.col_count; ++q) {
        const Column& c = columns_[static_cast<std::size_t>(q)];
        out.push_back({c.ix, c.iy, a, next_element(a), terms_[g].w_a, terms_[g].w_b, c.area_m2});
      }
    }
  }
  return out;
}

}  // namespace bt::beamtire

namespace bt::beamtire {

void SoilContact::column_updates(long b, const double* u_r) {
  const terrain::SoilParams& sp = grid_.params();
  std::vector<Update>& out = updates_[static_cast<std::size_t>(b)];
  out.clear();
  const long q1 = std::min(static_cast<long>(spans_.size()), (b + 1) * kSpanBlock);
  for (long q = b * kSpanBlock; q < q1; ++q) {
    const int a = spans_[static_cast<std::size_t>(q)];
    const auto ka = static_cast<std::size_t>(a), kb = static_cast<std::size_t>(next_element(a));
    const auto g0 = static_cast<std::size_t>(grp_begin_[ka]);
    const auto g1 = g0 + static_cast<std::size_t>(grp_count_[ka]);
    for (std::size_t g = g0; g < g1; ++g) {
      const GroupTerms& t = terms_[g];
      const Group& gr = groups_[g];
      const bool on_a = t.w_a > 0.0, on_b = t.w_b > 0.0;
      if (!on_a && !on_b) continue;
      const double s = t.z_m - (on_a ? t.k_a * u_r[ka] : 0.0) - (on_b ? t.k_b * u_r[kb] : 0.0);
      const terrain::ColumnPressure c = terrain::column_pressure_fast(
          s, gr.s_plastic_m, gr.s_elastic_m, k_, sp.n, sp.elastic_k_Pa_per_m);
      if (!(c.p_Pa > 0.0)) continue;
      const double dj = ((on_a ? t.w_a * vt_[ka] : 0.0) + (on_b ? t.w_b * vt_[kb] : 0.0)) * dt_;
      for (int q2 = gr.col_begin; q2 < gr.col_begin + gr.col_count; ++q2) {
        const Column& col = columns_[static_cast<std::size_t>(q2)];
        terrain::SoilCell* cell = col.cell;
        const double splast = cell ? static_cast<double>(cell->plastic_sinkage_m) : 0.0;
        const double target =
            c.plastic ? terrain::plastic_sinkage_after(s, c.p_Pa, sp.elastic_k_Pa_per_m) : splast;
        const double j = (cell ? static_cast<double>(cell->shear_disp_m) : 0.0) + dj;
        out.push_back({col.ix, col.iy, cell, target, s, c.p_Pa, j});
      }
    }
  }
}

void SoilContact::commit(const std::vector<int>& contact, const double* u_r, double patch_b_m) {
  if (dirty_) prepare();
  const terrain::SoilParams& sp = grid_.params();
  stale_ = true;
  for (int e : contact) u_commit_[static_cast<std::size_t>(e)] = u_r[e];
  // Every loaded column: its new plastic level and j, from its one tread height, per
  // block of spans (the blocks only read the soil's state).
  const long nb = span_block_count();
  if (updates_.size() < static_cast<std::size_t>(nb)) updates_.resize(static_cast<std::size_t>(nb));
  parallel::for_each(nb, parallel::use_team(big_, nb), parallel::Region::soil_commit,
                     [&](long b) { column_updates(b, u_r); });
  // The soil state changes below: no reaction of this step holds after it.
  std::fill(memo_u_.begin(), memo_u_.end(), kNaN);
  // Reset rule: a column unloaded at this step forgets its shear displacement.
  for (terrain::SoilCell* cell : loaded_cells_) cell->shear_disp_m = 0.0f;
  if (sp.bulldozing) released_.swap(loaded_);  // the previous contact (erosion seeds)
  loaded_.clear();
  loaded_cells_.clear();
  double displaced_m = 0.0;  // sum of the plastic sinkage increments (bulldozing)
  for (long b = 0; b < nb; ++b) {
    for (const Update& u : updates_[static_cast<std::size_t>(b)]) {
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
  }
  // The soil pressed out of the rut is heaped around the contact (loaded_ lists the
  // contact columns, each once: every column lies in one span).
  if (sp.bulldozing) bulldozer_.apply(grid_, loaded_, released_, displaced_m * cell_area_);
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

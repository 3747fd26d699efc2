#include "beamtire/beam_tyre.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "beamtire/beam_tyre_tangential.h"
#include "beamtire/normal_reaction.h"
#include "beamtire/parallel.h"

namespace bt::beamtire {

namespace {
bool same_pose(const RimPose& a, const RimPose& b) {
  return a.p_W == b.p_W && a.R_WC == b.R_WC && a.phi_rad == b.phi_rad && a.v_W == b.v_W &&
         a.omega_radps == b.omega_radps;
}
}  // namespace

BeamTyre::BeamTyre(const BeamTyreParams& p)
    : p_((validate(p), p)),
      lay_(p_),
      net_(p_.n_circ, p_.n_lat),
      el_(static_cast<std::size_t>(lay_.n)),
      cand_(static_cast<std::size_t>(lay_.n)),
      win_(p_, lay_) {
  const auto n = static_cast<std::size_t>(lay_.n);
  jac_.b.assign(4 * n, 0.0);
  last_.contact_list.reserve(n);
  tangential_ = std::make_unique<Tangential>(*this);
  net_.set_parallel_min_elements(p_.parallel_min_elements);
  net_.set_skip_clean(p_.skip_clean_steps);
}

BeamTyre::~BeamTyre() = default;

void BeamTyre::set_soil(terrain::SoilGrid* grid) {
  soil_pose_valid_ = soil_pose_provisional_ = false;
  if (!grid) {
    soil_.reset();
    soil_state_.clear();
    jac_.soil.clear();
    jac_.soil_dNv.clear();
    return;
  }
  soil_ = std::make_unique<SoilContact>(p_, *grid);
  soil_state_.assign(static_cast<std::size_t>(lay_.n), SoilContact::ElementState{});
  jac_.soil.assign(kSoilJacobianColumns * static_cast<std::size_t>(lay_.n), 0.0);
  jac_.soil_dNv.reserve(2 * static_cast<std::size_t>(lay_.n));
}

std::size_t BeamTyre::state_bytes() const {
  std::size_t b = 0;
  for (int d = 0; d < 3; ++d)
    b += (el_.u[d].capacity() + el_.f[d].capacity() + el_.u_commit[d].capacity()) * sizeof(double) +
         win_.stamp[d].capacity() * sizeof(std::uint32_t);
  b += el_.type_t.capacity() + (el_.value_t.capacity() + el_.rhs_t.capacity()) * sizeof(double);
  for (int d = 0; d < 2; ++d) b += win_.tcommit_cols[d].capacity() * sizeof(int);
  b += (el_.bound.capacity() + el_.rhs_r.capacity() + jac_.b.capacity() + cand_.t_m.capacity()) *
       sizeof(double);
  b += el_.type_r.capacity() + el_.active_r.capacity() + el_.contact.capacity();
  b += (cand_.of.capacity() + cand_.elem.capacity() + cand_.ray_e.capacity() +
        cand_.cols.capacity() + win_.seeds.capacity() + win_.live_cols.capacity() +
        last_.contact_list.capacity()) *
       sizeof(int);
  b += cand_.normal_W.capacity() * sizeof(Eigen::Vector3d) +
       cand_.rays.capacity() * sizeof(contact::Ray) +
       cand_.hits.capacity() * sizeof(contact::RayHit) +
       cand_.geom.capacity() * sizeof(SoilElementGeom) + cand_.ray_hit.capacity();
  b += (lay_.cos0.capacity() + lay_.sin0.capacity() + lay_.zlat.capacity()) * sizeof(double);
  if (soil_) {
    b += soil_->state_bytes() + soil_state_.capacity() * sizeof(SoilContact::ElementState) +
         (jac_.soil.capacity() + jac_.soil_dNv.capacity() + jac_.soil_diag.capacity() +
          jac_.soil_rhs.capacity() + jac_.soil_aprev.capacity() + jac_.soil_anext.capacity() +
          jac_.soil_dsdq.capacity()) *
             sizeof(double) +
         jac_.soil_k.capacity() * sizeof(int) + jac_.soil_solve.bytes();
  }
  return b;
}

void BeamTyre::element_out(int e, ElementOut& o) const {
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const auto k = static_cast<std::size_t>(e);
  const double z = lay_.zlat[static_cast<std::size_t>(e % p_.n_lat)];
  for (int d = 0; d < 3; ++d) o.u[d] = el_.u[d][k];
  o.u_W = o.u[0] * et + o.u[1] * ez + o.u[2] * er;
  o.p_W = last_.pose.p_W + z * ez + (p_.r_ref_m + o.u[2]) * er;
  o.tip_W = o.p_W + o.u[1] * ez + o.u[0] * et;
  o.contact = el_.contact[k] != 0;
  o.sinkage_m = o.shear_disp_m = 0.0;
  if (!o.contact) {
    o.F[0] = o.F[1] = o.F[2] = 0.0;
    o.F_W.setZero();
    o.pressure_Pa = 0.0;
    return;
  }
  if (soil_) {
    const SoilContact::ElementState& st = soil_state_[k];
    o.sinkage_m = st.sinkage_m;
    o.shear_disp_m = st.shear_disp_m;
  }
  const Eigen::Vector3d& n = cand_.normal_W[static_cast<std::size_t>(cand_.of[k])];
  const double N = normal_reaction(el_.f[2][k], n.dot(er));
  o.F_W = N * n + el_.f[0][k] * et + el_.f[1][k] * ez;
  o.F[0] = o.F_W.dot(et);
  o.F[1] = o.F_W.dot(ez);
  o.F[2] = o.F_W.dot(er);
  // On soil: the area-weighted mean over the element's columns.
  o.pressure_Pa = soil_ ? soil_state_[k].pressure_Pa : N / (p_.h_circ_m() * p_.h_lat_m());
}

Eigen::Vector3d BeamTyre::tip_W(int e) const {
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const auto k = static_cast<std::size_t>(e);
  const double z = lay_.zlat[static_cast<std::size_t>(e % p_.n_lat)];
  return last_.pose.p_W + (z + el_.u[1][k]) * ez + (p_.r_ref_m + el_.u[2][k]) * er +
         el_.u[0][k] * et;
}

double BeamTyre::normal_force_N(int e) const {
  const auto ee = static_cast<std::size_t>(e);
  if (!el_.contact[ee]) return 0.0;
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d& n = cand_.normal_W[static_cast<std::size_t>(cand_.of[ee])];
  return normal_reaction(el_.f[2][ee], n.dot(er));
}

Eigen::Vector3d BeamTyre::ground_force_W(int e) const {
  const auto ee = static_cast<std::size_t>(e);
  if (!el_.contact[ee]) return Eigen::Vector3d::Zero();
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d& n = cand_.normal_W[static_cast<std::size_t>(cand_.of[ee])];
  const double N = normal_reaction(el_.f[2][ee], n.dot(er));
  return N * n + el_.f[0][ee] * et + el_.f[1][ee] * ez;
}

double BeamTyre::force_N(Dir d, int e) const {
  const auto ee = static_cast<std::size_t>(e);
  if (!el_.contact[ee]) return 0.0;
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d F = ground_force_W(e);
  return d == Dir::theta ? F.dot(et) : d == Dir::z ? F.dot(ez) : F.dot(er);
}

double BeamTyre::radial_beam_force_N(int e) const {
  const auto k = static_cast<std::size_t>(e);
  double f = lay_.s[2].k_0 * el_.u[2][k];
  if (p_.damping_r_Nspm > 0.0 && last_.dt_s > 0.0)
    f += p_.damping_r_Nspm * (el_.u[2][k] - el_.u_commit[2][k]) / last_.dt_s;
  return f;
}

void BeamTyre::clear_stale(const ColumnWindow& old_w, const ColumnWindow& new_w, int d) {
  const std::uint32_t now = ++win_.eval_count;
  new_w.for_each_column([&](int i) { win_.stamp[d][static_cast<std::size_t>(i)] = now; });
  const int nl = p_.n_lat;
  old_w.for_each_column([&](int i) {
    if (win_.stamp[d][static_cast<std::size_t>(i)] == now) return;
    const auto base = static_cast<std::size_t>(i * nl);
    std::fill_n(el_.u[d].begin() + static_cast<long>(base), nl, 0.0);
    std::fill_n(el_.f[d].begin() + static_cast<long>(base), nl, 0.0);
  });
}

void BeamTyre::solve_radial(double dt_s) {
  DirectionStiffness s = lay_.s[2];
  const bool damped = p_.damping_r_Nspm > 0.0 && dt_s > 0.0;
  const double cdt = damped ? p_.damping_r_Nspm / dt_s : 0.0;
  s.k_0 += cdt;
  if (s.k_0 != win_.k0_eff) {
    win_.k0_eff = s.k_0;
    win_.halo_eff = halo_columns(s, p_.green_tol, p_.n_circ);
    win_.radial_valid = false;
  }
  if (damped) win_.seeds.insert(win_.seeds.end(), win_.live_cols.begin(), win_.live_cols.end());
  // The same seeds and halo build the same window: keep it (nothing is stale then).
  const bool keep = p_.keep_windows && win_.radial_valid && win_.seeds == win_.radial_seeds;
  last_.res.windows_kept = keep ? 1 : 0;
  if (!keep) {
    win_.radial_seeds = win_.seeds;
    win_.radial_valid = true;
    win_.old[2] = win_.now[2];
    win_.now[2].build(win_.seeds, win_.halo_eff);
    clear_stale(win_.old[2], win_.now[2], 2);
  }
  const int nl = p_.n_lat;
  if (damped) {
    win_.now[2].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        el_.rhs_r[base + j] = cdt * el_.u_commit[2][base + j];
    });
  }
  if (soil_) {
    // The spans' weights over this candidate set, and the neighbours' u the soil nodes'
    // reactions read: the solve's own array.
    soil_->prepare();
    soil_->bind_displacements(el_.u[2].data());
  }
  NodeSpec spec{el_.type_r.data(), el_.bound.data(), damped ? el_.rhs_r.data() : nullptr,
                el_.active_r.data(), soil_.get()};
  const SolveStats st = net_.solve(s, win_.now[2], spec, el_.u[2].data(), el_.f[2].data(),
                                   p_.solve_tol_m, p_.max_sweeps);
  if (!st.converged) {
    std::ostringstream m;
    m << "beam tyre: radial contact solve did not converge in " << st.sweeps
      << " sweeps (last change " << st.last_change_m << " m, " << cand_.elem.size()
      << " candidate elements)";
    throw std::runtime_error(m.str());
  }
  last_.res.window_columns = win_.now[2].columns();
  last_.res.sweeps = st.sweeps;
  last_.res.clean_skipped += st.skipped;
  for (int e : last_.contact_list) el_.contact[static_cast<std::size_t>(e)] = 0;
  last_.contact_list.clear();
  for (int e : cand_.elem) {
    const auto ee = static_cast<std::size_t>(e);
    if (el_.active_r[ee]) {
      last_.contact_list.push_back(e);
      el_.contact[ee] = 1;
    }
  }
  if (soil_) soil_states();
  contact_frames();
}

void BeamTyre::soil_states() {
  // Per contact element independent (SoilContact::state only reads the soil and its
  // caches; no reaction runs meanwhile): blocks over a team.
  const long n = static_cast<long>(last_.contact_list.size());
  const long blocks = (n + kSoilStateBlock - 1) / kSoilStateBlock;
  parallel::for_each(n, parallel::use_team(big(), blocks), parallel::Region::soil_state,
                     [&](long k) {
                       const int e = last_.contact_list[static_cast<std::size_t>(k)];
                       const auto ee = static_cast<std::size_t>(e);
                       soil_state_[ee] = soil_->state(e, el_.u[2][ee]);
                     });
}

void BeamTyre::contact_frames() {
  const long n = static_cast<long>(last_.contact_list.size());
  cf_.e_r.resize(static_cast<std::size_t>(n));
  cf_.e_theta.resize(static_cast<std::size_t>(n));
  cf_.normal_N.resize(static_cast<std::size_t>(n));
  // The pose's axes read once: e_r, e_theta depend on the column only.
  const Eigen::Vector3d x_C = last_.pose.R_WC.col(0), z_C = last_.pose.R_WC.col(2);
  const int nl = p_.n_lat;
  const long blocks = (n + parallel::kSumChunk - 1) / parallel::kSumChunk;
  // Whole chunks per thread: the split of the law's and the wrench's stages, which read
  // these frames.
  parallel::for_each_chunked(
      n, parallel::use_team(big(), blocks), parallel::Region::frames, [&](long k) {
        const auto kk = static_cast<std::size_t>(k);
        const int e = last_.contact_list[kk];
        const auto ee = static_cast<std::size_t>(e);
        Eigen::Vector3d& er = cf_.e_r[kk];
        column_axes(static_cast<std::size_t>(e / nl), x_C, z_C, er, cf_.e_theta[kk]);
        const Eigen::Vector3d& nrm = cand_.normal_W[static_cast<std::size_t>(cand_.of[ee])];
        cf_.normal_N[kk] = normal_reaction(el_.f[2][ee], nrm.dot(er));
      });
}

void BeamTyre::sum_wrench_chunk(const RimPose& pose, const Eigen::Vector3d& y_C, long ch) {
  const long n_contact = static_cast<long>(last_.contact_list.size());
  ChunkSums::Wrench p;
  p.F.setZero();
  p.M.setZero();
  p.cop.setZero();
  p.nsum.setZero();
  const long k1 = std::min(n_contact, (ch + 1) * parallel::kSumChunk);
  for (long k = ch * parallel::kSumChunk; k < k1; ++k) {
    const int e = last_.contact_list[static_cast<std::size_t>(k)];
    p.dmax = std::max(p.dmax, -el_.u[2][static_cast<std::size_t>(e)]);
    add_wrench_term(pose, y_C, static_cast<std::size_t>(k), e, p.F, p.M, p.cop, p.nsum, p.wsum);
  }
  sums_.wrench[static_cast<std::size_t>(ch)] = p;
}

void BeamTyre::sum_wrench(const RimPose& pose) {
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  // One team for the wrench and the patch extent: chunks of parallel::kSumChunk contact
  // elements, each in element order, then the chunk sums in chunk order on the leader
  // (one chunk: the plain serial loop).
  const long n_contact = static_cast<long>(last_.contact_list.size());
  const long n_chunks = std::max(1L, (n_contact + parallel::kSumChunk - 1) / parallel::kSumChunk);
  sums_.wrench.resize(static_cast<std::size_t>(n_chunks));
  sums_.extent.resize(static_cast<std::size_t>(n_chunks));
  bool finite = true;
  parallel::team(parallel::use_team(big(), n_chunks), parallel::Region::wrench,
                 [&](const parallel::Team& t) {
                   for (long ch = t.lo(n_chunks); ch < t.hi(n_chunks); ++ch)
                     sum_wrench_chunk(pose, y_C, ch);
                   t.barrier();
                   if (t.leader()) finite = combine_wrench(pose);
                   t.barrier();
                   if (!finite || n_contact == 0) return;
                   for (long ch = t.lo(n_chunks); ch < t.hi(n_chunks); ++ch)
                     patch_extent_chunk(pose, y_C, ch);
                   t.barrier();
                   if (t.leader()) combine_patch_extent();
                 });
  if (!finite) {
    throw std::runtime_error("beam tyre: non-finite rim wrench (check stiffnesses and ground)");
  }
  last_.res.sinkage_m = 0.0;
  last_.res.rim_sinkage_m = -1e300;
  if (soil_) {
    double sw = 0.0, ss = 0.0;
    for (int e : last_.contact_list) {
      const auto ee = static_cast<std::size_t>(e);
      const SoilContact::ElementState& st = soil_state_[ee];
      sw += st.normal_N;
      ss += st.normal_N * st.sinkage_m;
      // The rim point on this ray lies a beam length (r_ref + u_r - r_rim) above the tip.
      const double beam = p_.r_ref_m + el_.u[2][ee] - p_.r_rim_m;
      last_.res.rim_sinkage_m =
          std::max(last_.res.rim_sinkage_m, st.sinkage_m - beam * -soil_->e_rz(e));
    }
    if (sw > 0.0) last_.res.sinkage_m = ss / sw;
  }
}

bool BeamTyre::combine_wrench(const RimPose& pose) {
  const std::vector<ChunkSums::Wrench>& partial = sums_.wrench;
  Eigen::Vector3d F = partial[0].F, M = partial[0].M;
  Eigen::Vector3d cop = partial[0].cop, nsum = partial[0].nsum;
  double wsum = partial[0].wsum, dmax = partial[0].dmax;
  for (std::size_t ch = 1; ch < partial.size(); ++ch) {
    F += partial[ch].F;
    M += partial[ch].M;
    cop += partial[ch].cop;
    nsum += partial[ch].nsum;
    wsum += partial[ch].wsum;
    dmax = std::max(dmax, partial[ch].dmax);
  }
  if (!F.allFinite() || !M.allFinite()) return false;
  last_.res.F_W = F;
  last_.res.M_W = M;
  last_.res.max_deflection_m = dmax;
  sum_patch(pose, cop, nsum, wsum);
  return true;
}

void BeamTyre::add_wrench_term(const RimPose& pose, const Eigen::Vector3d& y_C, std::size_t k,
                               int e, Eigen::Vector3d& F, Eigen::Vector3d& M, Eigen::Vector3d& cop,
                               Eigen::Vector3d& nsum, double& wsum) const {
  const auto ee = static_cast<std::size_t>(e);
  const Eigen::Vector3d& er = cf_.e_r[k];
  const Eigen::Vector3d& et = cf_.e_theta[k];
  const Eigen::Vector3d& n = cand_.normal_W[static_cast<std::size_t>(cand_.of[ee])];
  const double N = cf_.normal_N[k];
  const Eigen::Vector3d Fe = N * n + el_.f[0][ee] * et + el_.f[1][ee] * y_C;
  const Eigen::Vector3d arm =
      lay_.zlat[static_cast<std::size_t>(e % p_.n_lat)] * y_C + (p_.r_ref_m + el_.u[2][ee]) * er;
  F += Fe;
  M += arm.cross(Fe);
  const double w = N;
  cop += w * (pose.p_W + arm);
  nsum += w * n;
  wsum += w;
}

void BeamTyre::sum_patch(const RimPose& pose, const Eigen::Vector3d& cop,
                         const Eigen::Vector3d& nsum, double wsum) {
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const Eigen::Vector3d& F = last_.res.F_W;
  const Eigen::Vector3d& M = last_.res.M_W;
  ContactPatch& pc = last_.res.patch;
  pc = ContactPatch{};
  pc.n_contact = static_cast<int>(last_.contact_list.size());
  if (wsum > 0.0) {
    pc.p_cop_W = cop / wsum;
    pc.normal_W = nsum.normalized();
  } else {
    pc.p_cop_W = pose.p_W - p_.r_ref_m * pose.R_WC.col(2);
    pc.normal_W = Eigen::Vector3d::UnitZ();
  }
  const Eigen::Vector3d n = pc.normal_W;
  Eigen::Vector3d x_H = y_C.cross(n);
  if (x_H.norm() < 1e-12) x_H = pose.R_WC.col(0);
  x_H.normalize();
  const Eigen::Vector3d y_H = n.cross(x_H);
  last_.res.R_WH.col(0) = x_H;
  last_.res.R_WH.col(1) = y_H;
  last_.res.R_WH.col(2) = n;
  last_.res.F_H = last_.res.R_WH.transpose() * F;
  last_.res.M_H = last_.res.R_WH.transpose() * (M + (pose.p_W - pc.p_cop_W).cross(F));
  pc.load_N = F.dot(n);
  pc.loaded_radius_m = wsum > 0.0 ? (pc.p_cop_W - pose.p_W).norm() : p_.r_ref_m;
}

void BeamTyre::patch_extent_chunk(const RimPose& pose, const Eigen::Vector3d& y_C, long ch) {
  // Extent per chunk, then over the chunks (min / max do not depend on the order).
  const long n_contact = static_cast<long>(last_.contact_list.size());
  const Eigen::Vector3d x_H = last_.res.R_WH.col(0), y_H = last_.res.R_WH.col(1);
  const Eigen::Vector3d& p_cop = last_.res.patch.p_cop_W;
  std::array<double, 4> b = {1e300, -1e300, 1e300, -1e300};
  const long k1 = std::min(n_contact, (ch + 1) * parallel::kSumChunk);
  for (long k = ch * parallel::kSumChunk; k < k1; ++k) {
    const int e = last_.contact_list[static_cast<std::size_t>(k)];
    const auto ee = static_cast<std::size_t>(e);
    const Eigen::Vector3d& er = cf_.e_r[static_cast<std::size_t>(k)];
    const Eigen::Vector3d q = lay_.zlat[static_cast<std::size_t>(e % p_.n_lat)] * y_C +
                              (p_.r_ref_m + el_.u[2][ee]) * er + pose.p_W - p_cop;
    const double x = q.dot(x_H), y = q.dot(y_H);
    b[0] = std::min(b[0], x);
    b[1] = std::max(b[1], x);
    b[2] = std::min(b[2], y);
    b[3] = std::max(b[3], y);
  }
  sums_.extent[static_cast<std::size_t>(ch)] = b;
}

void BeamTyre::combine_patch_extent() {
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (const std::array<double, 4>& b : sums_.extent) {
    xlo = std::min(xlo, b[0]);
    xhi = std::max(xhi, b[1]);
    ylo = std::min(ylo, b[2]);
    yhi = std::max(yhi, b[3]);
  }
  ContactPatch& pc = last_.res.patch;
  pc.length_m = xhi - xlo + p_.h_circ_m();
  pc.width_m = yhi - ylo + p_.h_lat_m();
}

const BeamResult& BeamTyre::evaluate(const RimPose& pose, const contact::Ground& ground,
                                     double dt_s, BeamJacobian* jac) {
  if (!pose.p_W.allFinite() || !pose.R_WC.allFinite() || !std::isfinite(pose.phi_rad)) {
    throw std::runtime_error("beam tyre: non-finite rim pose");
  }
  last_.pose = pose;
  last_.cphi = std::cos(pose.phi_rad);
  last_.sphi = std::sin(pose.phi_rad);
  last_.dt_s = dt_s;
  StageClock clock(stages_);
  if (soil_) {
    if (!soil_pose_valid_) {
      soil_pose_ = pose;
      soil_pose_valid_ = soil_pose_provisional_ = true;
    }
    soil_->begin(dt_s);
  }
  // One team for every stage of a large tyre's evaluation (parallel.h: each stage's blocks
  // handed to the crew, the bookkeeping between them on its leader), on soil too: its ray
  // batch is cast in the team's blocks, not by the ground's own parallel loop.
  parallel::evaluation(one_region(), [&] { evaluate_stages(pose, ground, dt_s, jac, clock); });
  ++stages_.evaluations;
  last_.evaluated = true;
  return last_.res;
}

void BeamTyre::evaluate_stages(const RimPose& pose, const contact::Ground& ground, double dt_s,
                               BeamJacobian* jac, StageClock& clock) {
  find_candidates(pose, ground);
  clock.lap(Stage::rays);
  last_.res.clean_skipped = 0;
  solve_radial(dt_s);
  clock.lap(Stage::radial);
  last_.res.tangential_solves = last_.res.tangential_reused = 0;
  if (law_) {
    const double tangential0_s = stages_[Stage::tangential];
    // last_.pose, not the caller's: the law reads the pose again in jacobian() and commit().
    tangential_->prepare(last_.pose, dt_s);
    law_->apply(*tangential_);
    for (int d = 0; d < 2; ++d) {
      if (tangential_->solved(d)) continue;
      // Not solved this time: the direction is force free.
      tangential_->forget(d);
      win_.old[d] = win_.now[d];
      win_.seeds.clear();
      win_.now[d].build(win_.seeds, 0);
      clear_stale(win_.old[d], win_.now[d], d);
    }
    clock.lap(Stage::friction);
    // The law's net solves were timed as their own stage.
    stages_[Stage::friction] -= stages_[Stage::tangential] - tangential0_s;
  }
  sum_wrench(pose);
  clock.lap(Stage::wrench);
  if (jac) {
    jacobian(pose, *jac);
    clock.lap(Stage::jacobian);
    ++stages_.jacobians;
  }
}

void BeamTyre::jacobian(BeamJacobian& jac) {
  if (!last_.evaluated) throw std::logic_error("beam tyre: jacobian() before any evaluation");
  StageClock clock(stages_);
  parallel::evaluation(one_region(), [&] { jacobian(last_.pose, jac); });
  clock.lap(Stage::jacobian);
  ++stages_.jacobians;
}

void BeamTyre::commit(const RimPose& pose, const contact::Ground& ground, double dt_s) {
  if (soil_ && soil_pose_provisional_) {
    // The first accepted step: its footprints on its own pose, whatever was tried first.
    soil_pose_ = pose;
    soil_pose_provisional_ = false;
    soil_->rebuild_footprints();
    last_.evaluated = false;
  }
  if (!last_.evaluated || !same_pose(pose, last_.pose) || dt_s != last_.dt_s)
    evaluate(pose, ground, dt_s);
  const int nl = p_.n_lat;
  // Radial: committed displacement is what the damper remembers.
  win_.live_cols.clear();
  if (p_.damping_r_Nspm > 0.0) {
    double umax = 0.0;
    win_.now[2].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        umax = std::max(umax, std::abs(el_.u[2][base + j]));
    });
    const double live_tol = p_.green_tol * umax;
    win_.now[2].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      double cmax = 0.0;
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        cmax = std::max(cmax, std::abs(el_.u[2][base + j]));
      const bool live = cmax > live_tol && cmax > 0.0;
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        el_.u_commit[2][base + j] = live ? el_.u[2][base + j] : 0.0;
      if (live) win_.live_cols.push_back(i);
    });
  }
  // Tangential: committed displacements for the friction law's history.
  for (int d = 0; d < 2; ++d) {
    for (int i : win_.tcommit_cols[d])
      std::fill_n(el_.u_commit[d].begin() + static_cast<long>(i) * nl, nl, 0.0);
    win_.tcommit_cols[d].clear();
    win_.now[d].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      std::copy_n(el_.u[d].begin() + static_cast<long>(base), nl,
                  el_.u_commit[d].begin() + static_cast<long>(base));
      win_.tcommit_cols[d].push_back(i);
    });
  }
  if (law_) law_->commit(*tangential_);
  if (soil_) {
    StageClock clock(stages_);
    const ContactPatch& pc = last_.res.patch;
    soil_->commit(last_.contact_list, el_.u[2].data(), std::min(pc.length_m, pc.width_m));
    soil_pose_ = pose;
    soil_pose_valid_ = true;
    clock.lap(Stage::soil);
  }
}

}  // namespace bt::beamtire

#include "beamtire/beam_tyre.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "beamtire/parallel.h"

namespace bt::beamtire {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Is some angle alpha + 2 pi k inside [a, b]?
bool angle_in(double alpha, double a, double b) {
  return std::ceil((a - alpha) / kTwoPi) <= std::floor((b - alpha) / kTwoPi);
}

bool same_pose(const RimPose& a, const RimPose& b) {
  return a.p_W == b.p_W && a.R_WC == b.R_WC && a.phi_rad == b.phi_rad && a.v_W == b.v_W &&
         a.omega_radps == b.omega_radps;
}
}  // namespace

// ---------------------------------------------------------------------------------
// The tangential solve handed to a friction law.
class BeamTyre::Tangential final : public TangentialSolve {
 public:
  explicit Tangential(BeamTyre& t) : t_(t) {
    const auto n = static_cast<std::size_t>(t.n_);
    elems_.reserve(n);
    for (auto& v : force_) v.reserve(n);
    for (auto& v : disp_) v.reserve(n);
  }

  // Describes the current contact set; called after the radial solve.
  void prepare(const RimPose& pose, double dt_s) {
    pose_ = &pose;
    dt_ = dt_s;
    const Eigen::Vector3d y_C = pose.R_WC.col(1);
    const long n = static_cast<long>(t_.contact_list_.size());
    elems_.resize(static_cast<std::size_t>(n));
    // Independent per element: parallel above one sum chunk.
    parallel::for_each(n, n > parallel::kSumChunk, [&](long k) {
      const int e = t_.contact_list_[static_cast<std::size_t>(k)];
      ContactElement c;
      c.element = e;
      c.i = e / t_.p_.n_lat;
      c.j = e % t_.p_.n_lat;
      c.normal_N = t_.normal_force_N(e);
      c.psi_rad = kTwoPi * c.i / t_.p_.n_circ + pose.phi_rad;
      t_.frame_W(e, c.e_r_W, c.e_theta_W, c.e_z_W);
      const double r = t_.p_.r_ref_m + t_.u_[2][static_cast<std::size_t>(e)];
      const Eigen::Vector3d arm = t_.zlat_[static_cast<std::size_t>(c.j)] * y_C + r * c.e_r_W;
      c.p_W = pose.p_W + arm;
      c.normal_W = t_.cand_n_[static_cast<std::size_t>(t_.cand_of_[static_cast<std::size_t>(e)])];
      c.v_W = pose.v_W + pose.omega_radps * y_C.cross(arm);
      if (t_.soil_) {
        const SoilContact::ElementState& st = t_.soil_state_[static_cast<std::size_t>(e)];
        c.shear_limit_N = st.shear_limit_N;
        c.shear_dlimit_dN = st.shear_dlimit_dN;
        c.shear_dlimit_dj = st.shear_dlimit_dj;
        const double erz = t_.soil_->e_rz(e);
        const double ks = erz * erz * st.dN_ds, k0 = t_.k0_eff_;
        c.normal_k_Npm = ks > 0.0 ? k0 * ks / (k0 + ks) : 0.0;
      }
      elems_[static_cast<std::size_t>(k)] = c;
    });
    for (int d = 0; d < 2; ++d) {
      force_[d].assign(elems_.size(), 0.0);
      disp_[d].assign(elems_.size(), 0.0);
      solved_[d] = false;
    }
  }

  int count() const override { return static_cast<int>(elems_.size()); }
  const ContactElement& element(int k) const override {
    return elems_[static_cast<std::size_t>(k)];
  }
  void set_normal_gradient(int k, const Eigen::Vector4d& dN_dq) {
    elems_[static_cast<std::size_t>(k)].dN_dq = dN_dq;
  }
  const Eigen::Vector3d& hub_p_W() const override { return pose_->p_W; }
  const Eigen::Vector3d& hub_v_W() const override { return pose_->v_W; }
  double omega_radps() const override { return pose_->omega_radps; }
  double dt_s() const override { return dt_; }
  double r_ref_m() const override { return t_.p_.r_ref_m; }
  double committed_u(TangentialDir d, int e) const override {
    return t_.u_commit_[static_cast<int>(d)][static_cast<std::size_t>(e)];
  }
  double force_N(TangentialDir d, int k) const override {
    return force_[static_cast<int>(d)][static_cast<std::size_t>(k)];
  }
  double u_m(TangentialDir d, int k) const override {
    return disp_[static_cast<int>(d)][static_cast<std::size_t>(k)];
  }

  void solve(TangentialDir dir, const TangentialMode* mode, const double* value, double* force_out,
             double* disp_out) override {
    const StageTimes::Clock::time_point t0 = StageTimes::Clock::now();
    const int d = static_cast<int>(dir);
    BeamTyre& t = t_;
    const int nl = t.p_.n_lat;
    t.seeds_.clear();
    for (const ContactElement& c : elems_) t.seeds_.push_back(c.i);
    t.old_win_[d] = t.win_[d];
    t.win_[d].build(t.seeds_, t.halo_[d]);
    t.clear_stale(t.old_win_[d], t.win_[d], d);
    auto& type = t.type_t_;
    auto& val = t.value_t_;
    auto& rhs = t.rhs_t_;
    const std::size_t n = elems_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const auto e = static_cast<std::size_t>(elems_[k].element);
      if (mode[k] == TangentialMode::displacement) {
        type[e] = kFixed;
        val[e] = value[k];
      } else {
        rhs[e] = value[k];
      }
    }
    NodeSpec spec{type.data(), val.data(), rhs.data(), nullptr};
    // One displacement U prescribed on the whole contact set: the net is linear, so
    // the solution is U times the set's unit response. While the set (and so the
    // window) is the one of the last solve of this direction, the last solution
    // scaled by U / U_last is that solution (to the solver tolerance times the ratio,
    // kept small): no sweeps. This is the kinematic law's case within a step's Newton
    // iterations and between steps until the patch moves by a column.
    const double U = uniform_displacement(mode, value);
    ++t.res_.tangential_solves;
    SolveStats st;
    const bool reuse =
        U != 0.0 && last_U_[d] != 0.0 && std::abs(U) <= 10.0 * std::abs(last_U_[d]) &&
        std::abs(last_U_[d]) > 1e4 * t.p_.solve_tol_m && last_set_[d] == t.contact_list_;
    if (reuse) {
      const double c = U / last_U_[d];
      const int nlat = t.p_.n_lat;
      t.win_[d].for_each_column([&](int i) {
        const auto base = static_cast<std::size_t>(i) * static_cast<std::size_t>(nlat);
        for (std::size_t j = 0; j < static_cast<std::size_t>(nlat); ++j) {
          t.u_[d][base + j] *= c;
          t.f_[d][base + j] *= c;
        }
      });
      // Exact on the contact set itself.
      for (std::size_t k = 0; k < n; ++k) t.u_[d][static_cast<std::size_t>(elems_[k].element)] = U;
      st.converged = true;
      ++t.res_.tangential_reused;
    } else {
      st = t.net_.solve(t.s_[d], t.win_[d], spec, t.u_[d].data(), t.f_[d].data(), t.p_.solve_tol_m,
                        t.p_.max_sweeps);
    }
    if (st.converged && U != 0.0 && std::abs(U) > 1e4 * t.p_.solve_tol_m) {
      last_U_[d] = U;
      if (!reuse) last_set_[d] = t.contact_list_;
    } else {
      last_U_[d] = 0.0;
    }
    if (!st.converged) {
      std::ostringstream m;
      m << "beam tyre: tangential solve (" << (d == 0 ? "theta" : "z") << ") did not converge in "
        << st.sweeps << " sweeps (last change " << st.last_change_m << " m)";
      throw std::runtime_error(m.str());
    }
    for (std::size_t k = 0; k < n; ++k) {
      const auto e = static_cast<std::size_t>(elems_[k].element);
      if (mode[k] == TangentialMode::force) t.f_[d][e] = value[k];
      force_[d][k] = t.f_[d][e];
      disp_[d][k] = t.u_[d][e];
      if (force_out) force_out[k] = force_[d][k];
      if (disp_out) disp_out[k] = disp_[d][k];
      type[e] = kFree;
      val[e] = 0.0;
      rhs[e] = 0.0;
    }
    (void)nl;
    solved_[d] = true;
    t.stages_[Stage::tangential] +=
        std::chrono::duration<double>(StageTimes::Clock::now() - t0).count();
  }

  bool solved(int d) const { return solved_[d]; }
  // The direction's solution was cleared (not solved this evaluation): nothing to
  // scale next time.
  void forget(int d) { last_U_[d] = 0.0; }

 private:
  BeamTyre& t_;
  const RimPose* pose_ = nullptr;
  double dt_ = 0.0;
  std::vector<ContactElement> elems_;
  std::vector<double> force_[2], disp_[2];
  bool solved_[2] = {false, false};
  // The last solve per direction, when it prescribed one displacement on the whole
  // contact set: that value (0: none) and the contact set.
  double last_U_[2] = {0.0, 0.0};
  std::vector<int> last_set_[2];

  // The common prescribed displacement when every element is displacement-driven to
  // the same value, else 0.
  double uniform_displacement(const TangentialMode* mode, const double* value) const {
    const std::size_t n = elems_.size();
    if (n == 0) return 0.0;
    for (std::size_t k = 0; k < n; ++k)
      if (mode[k] != TangentialMode::displacement || value[k] != value[0]) return 0.0;
    return value[0];
  }
};

// ---------------------------------------------------------------------------------
BeamTyre::BeamTyre(const BeamTyreParams& p) : p_(p), n_(0), net_((validate(p), p.n_circ), p.n_lat) {
  n_ = p_.n_circ * p_.n_lat;
  const auto n = static_cast<std::size_t>(n_);
  const auto nc = static_cast<std::size_t>(p_.n_circ);
  for (int d = 0; d < 3; ++d) {
    s_[d] = direction(p_.k, static_cast<Dir>(d));
    halo_[d] = halo_columns(s_[d], p_.green_tol, p_.n_circ);
    u_[d].assign(n, 0.0);
    f_[d].assign(n, 0.0);
    u_commit_[d].assign(n, 0.0);
    stamp_[d].assign(nc, 0u);
    win_[d].reset(p_.n_circ);
    old_win_[d].reset(p_.n_circ);
  }
  type_t_.assign(n, kFree);
  value_t_.assign(n, 0.0);
  rhs_t_.assign(n, 0.0);
  for (int d = 0; d < 2; ++d) tcommit_cols_[d].reserve(nc);
  bound_.assign(n, 0.0);
  rhs_.assign(n, 0.0);
  type_r_.assign(n, kFree);
  active_r_.assign(n, 0);
  contact_flag_.assign(n, 0);
  cand_of_.assign(n, -1);
  jac_b_.assign(4 * n, 0.0);
  cand_e_.reserve(n);
  cand_t_.reserve(n);
  cand_n_.reserve(n);
  // Ray batch: an eighth of the net (the patch rarely exceeds it), 64 to 4096 rays.
  const std::size_t batch = std::clamp<std::size_t>(n / 8, 64, kRayBatch);
  rays_.reserve(batch);
  hits_.resize(batch);
  ray_e_.reserve(batch);
  seeds_.reserve(2 * nc);
  live_cols_.reserve(nc);
  contact_list_.reserve(n);
  sector_stack_.reserve(256);
  cos0_.resize(nc);
  sin0_.resize(nc);
  for (std::size_t i = 0; i < nc; ++i) {
    const double a = kTwoPi * static_cast<double>(i) / p_.n_circ;
    cos0_[i] = std::cos(a);
    sin0_[i] = std::sin(a);
  }
  zlat_.resize(static_cast<std::size_t>(p_.n_lat));
  for (int j = 0; j < p_.n_lat; ++j)
    zlat_[static_cast<std::size_t>(j)] = -0.5 * p_.width_m + (j + 0.5) * p_.h_lat_m();
  tangential_ = std::make_unique<Tangential>(*this);
  k0_eff_ = s_[2].k_0;
  halo_eff_ = halo_[2];
  net_.set_parallel_min_elements(p_.parallel_min_elements);
}

BeamTyre::~BeamTyre() = default;

void BeamTyre::set_soil(terrain::SoilGrid* grid) {
  if (!grid) {
    soil_.reset();
    soil_state_.clear();
    soil_jac_.clear();
    return;
  }
  soil_ = std::make_unique<SoilContact>(p_, *grid);
  soil_state_.assign(static_cast<std::size_t>(n_), SoilContact::ElementState{});
  soil_jac_.assign(4 * static_cast<std::size_t>(n_), 0.0);
}

std::size_t BeamTyre::state_bytes() const {
  std::size_t b = 0;
  for (int d = 0; d < 3; ++d)
    b += (u_[d].capacity() + f_[d].capacity() + u_commit_[d].capacity()) * sizeof(double) +
         stamp_[d].capacity() * sizeof(std::uint32_t);
  b += type_t_.capacity() + (value_t_.capacity() + rhs_t_.capacity()) * sizeof(double);
  for (int d = 0; d < 2; ++d) b += tcommit_cols_[d].capacity() * sizeof(int);
  b += (bound_.capacity() + rhs_.capacity() + jac_b_.capacity() + cand_t_.capacity()) *
       sizeof(double);
  b += type_r_.capacity() + active_r_.capacity() + contact_flag_.capacity();
  b += (cand_of_.capacity() + cand_e_.capacity() + ray_e_.capacity() + seeds_.capacity() +
        live_cols_.capacity() + contact_list_.capacity()) *
       sizeof(int);
  b += cand_n_.capacity() * sizeof(Eigen::Vector3d) + rays_.capacity() * sizeof(contact::Ray) +
       hits_.capacity() * sizeof(contact::RayHit);
  b += (cos0_.capacity() + sin0_.capacity() + zlat_.capacity()) * sizeof(double);
  if (soil_) {
    b += soil_->state_bytes() + soil_state_.capacity() * sizeof(SoilContact::ElementState) +
         soil_jac_.capacity() * sizeof(double);
  }
  return b;
}

void BeamTyre::element_out(int e, ElementOut& o) const {
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const auto k = static_cast<std::size_t>(e);
  const double z = zlat_[static_cast<std::size_t>(e % p_.n_lat)];
  for (int d = 0; d < 3; ++d) o.u[d] = u_[d][k];
  o.u_W = o.u[0] * et + o.u[1] * ez + o.u[2] * er;
  o.p_W = pose_.p_W + z * ez + (p_.r_ref_m + o.u[2]) * er;
  o.tip_W = o.p_W + o.u[1] * ez + o.u[0] * et;
  o.contact = contact_flag_[k] != 0;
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
  const Eigen::Vector3d& n = cand_n_[static_cast<std::size_t>(cand_of_[k])];
  const double N = -f_[2][k] / std::max(0.2, std::abs(n.dot(er)));
  o.F_W = N * n + f_[0][k] * et + f_[1][k] * ez;
  o.F[0] = o.F_W.dot(et);
  o.F[1] = o.F_W.dot(ez);
  o.F[2] = o.F_W.dot(er);
  o.pressure_Pa = N / (p_.h_circ_m() * p_.h_lat_m());
}

Eigen::Vector3d BeamTyre::tip_W(int e) const {
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const auto k = static_cast<std::size_t>(e);
  const double z = zlat_[static_cast<std::size_t>(e % p_.n_lat)];
  return pose_.p_W + (z + u_[1][k]) * ez + (p_.r_ref_m + u_[2][k]) * er + u_[0][k] * et;
}

double BeamTyre::normal_force_N(int e) const {
  const auto ee = static_cast<std::size_t>(e);
  if (!contact_flag_[ee]) return 0.0;
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d& n = cand_n_[static_cast<std::size_t>(cand_of_[ee])];
  return -f_[2][ee] / std::max(0.2, std::abs(n.dot(er)));
}

Eigen::Vector3d BeamTyre::ground_force_W(int e) const {
  const auto ee = static_cast<std::size_t>(e);
  if (!contact_flag_[ee]) return Eigen::Vector3d::Zero();
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d& n = cand_n_[static_cast<std::size_t>(cand_of_[ee])];
  const double N = -f_[2][ee] / std::max(0.2, std::abs(n.dot(er)));
  return N * n + f_[0][ee] * et + f_[1][ee] * ez;
}

double BeamTyre::force_N(Dir d, int e) const {
  const auto ee = static_cast<std::size_t>(e);
  if (!contact_flag_[ee]) return 0.0;
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d F = ground_force_W(e);
  return d == Dir::theta ? F.dot(et) : d == Dir::z ? F.dot(ez) : F.dot(er);
}

double BeamTyre::radial_beam_force_N(int e) const {
  const auto k = static_cast<std::size_t>(e);
  double f = s_[2].k_0 * u_[2][k];
  if (p_.damping_r_Nspm > 0.0 && dt_last_ > 0.0)
    f += p_.damping_r_Nspm * (u_[2][k] - u_commit_[2][k]) / dt_last_;
  return f;
}

// Sectors of the wheel (column ranges) are culled with the ground's broad phase;
// surviving leaves cast one ray per element, all in one batch.
void BeamTyre::find_candidates(const RimPose& pose, const contact::Ground& ground) {
  for (int e : cand_e_) {
    cand_of_[static_cast<std::size_t>(e)] = -1;
    type_r_[static_cast<std::size_t>(e)] = kFree;
  }
  cand_e_.clear();
  cand_t_.clear();
  cand_n_.clear();
  rays_.clear();
  ray_e_.clear();
  seeds_.clear();
  rays_cast_ = 0;

  const int nc = p_.n_circ, nl = p_.n_lat;
  const double r = p_.r_ref_m, half_b = 0.5 * p_.width_m;
  const Eigen::Vector3d x_C = pose.R_WC.col(0), y_C = pose.R_WC.col(1), z_C = pose.R_WC.col(2);
  const double cp = cphi_, sp = sphi_;
  constexpr int kLeaf = 4;
  const int top = std::min(nc, 8);
  sector_stack_.clear();
  for (int k = top - 1; k >= 0; --k) {
    sector_stack_.push_back(static_cast<int>(static_cast<long>(nc) * k / top));
    sector_stack_.push_back(static_cast<int>(static_cast<long>(nc) * (k + 1) / top));
  }
  while (!sector_stack_.empty()) {
    const int b = sector_stack_.back();
    sector_stack_.pop_back();
    const int a = sector_stack_.back();
    sector_stack_.pop_back();
    // Bounding box of the sector's rays in the wheel plane: the hub and the arc of
    // tips at radius r between the first and last element angle. Point at angle psi:
    // r (cos psi, -sin psi) in (x_C, z_C).
    const double pa = kTwoPi * a / nc + pose.phi_rad;
    const double pb = kTwoPi * (b - 1) / nc + pose.phi_rad;
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b - 1);
    const double ca = cos0_[ia] * cp - sin0_[ia] * sp, sa = sin0_[ia] * cp + cos0_[ia] * sp;
    const double cb = cos0_[ib] * cp - sin0_[ib] * sp, sb = sin0_[ib] * cp + cos0_[ib] * sp;
    double xlo = std::min({0.0, r * ca, r * cb});
    double xhi = std::max({0.0, r * ca, r * cb});
    double zlo = std::min({0.0, -r * sa, -r * sb});
    double zhi = std::max({0.0, -r * sa, -r * sb});
    if (angle_in(0.0, pa, pb)) xhi = r;
    if (angle_in(std::numbers::pi, pa, pb)) xlo = -r;
    if (angle_in(0.5 * std::numbers::pi, pa, pb)) zlo = -r;
    if (angle_in(1.5 * std::numbers::pi, pa, pb)) zhi = r;
    contact::Aabb box;
    box.lo_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    box.hi_W = -box.lo_W;
    for (int cx = 0; cx < 2; ++cx)
      for (int cy = 0; cy < 2; ++cy)
        for (int cz = 0; cz < 2; ++cz) {
          const Eigen::Vector3d q = pose.p_W + (cx ? xhi : xlo) * x_C +
                                    (cy ? half_b : -half_b) * y_C + (cz ? zhi : zlo) * z_C;
          box.lo_W = box.lo_W.cwiseMin(q);
          box.hi_W = box.hi_W.cwiseMax(q);
        }
    const double pad = 1e-9 * (1.0 + r);
    box.lo_W.array() -= pad;
    box.hi_W.array() += pad;
    if (!ground.may_touch(box)) continue;
    if (b - a > kLeaf) {
      const int m = a + (b - a) / 2;
      sector_stack_.push_back(m);
      sector_stack_.push_back(b);
      sector_stack_.push_back(a);
      sector_stack_.push_back(m);
      continue;
    }
    for (int i = a; i < b; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double c = cos0_[ii] * cp - sin0_[ii] * sp;
      const double s = sin0_[ii] * cp + cos0_[ii] * sp;
      const Eigen::Vector3d dir = c * x_C - s * z_C;
      for (int j = 0; j < nl; ++j) {
        contact::Ray ray;
        ray.origin_W = pose.p_W + zlat_[static_cast<std::size_t>(j)] * y_C;
        ray.dir_W = dir;
        ray.t_max_m = r;
        rays_.push_back(ray);
        ray_e_.push_back(i * nl + j);
        if (rays_.size() == rays_.capacity()) flush_rays(ground);
      }
    }
  }
  flush_rays(ground);
  res_.rays = rays_cast_;
  res_.candidates = static_cast<int>(cand_e_.size());
}

void BeamTyre::flush_rays(const contact::Ground& ground) {
  if (rays_.empty()) return;
  const double r = p_.r_ref_m;
  const int nl = p_.n_lat;
  ground.cast_rays(rays_.data(), hits_.data(), rays_.size());
  rays_cast_ += static_cast<int>(rays_.size());
  for (std::size_t k = 0; k < rays_.size(); ++k) {
    const contact::RayHit& h = hits_[k];
    if (!(h.t_m < r)) continue;
    if (!std::isfinite(h.t_m) || h.t_m < 0.0)
      throw std::runtime_error("beam tyre: ground returned an invalid ray hit distance");
    const int e = ray_e_[k];
    const auto ee = static_cast<std::size_t>(e);
    if (soil_) {
      // On soil the element bears on the vertical columns under it (soil_contact.h).
      SoilElementGeom g;
      g.element = e;
      g.origin_W = rays_[k].origin_W;
      g.e_r_W = rays_[k].dir_W;
      Eigen::Vector3d er, et, ez;
      frame_W(e, er, et, ez);
      g.e_theta_W = et;
      g.t_hit_m = h.t_m;
      const Eigen::Vector3d arm = g.origin_W - pose_.p_W + h.t_m * er;
      const Eigen::Vector3d v = pose_.v_W + pose_.omega_radps * ez.cross(arm);
      g.v_z_mps = v.z();
      g.v_t_mps = std::hypot(v.x(), v.y());
      if (!soil_->add(g)) continue;
      cand_of_[ee] = static_cast<int>(cand_e_.size());
      cand_e_.push_back(e);
      cand_t_.push_back(h.t_m);
      cand_n_.push_back(Eigen::Vector3d::UnitZ());
      type_r_[ee] = kSoil;
      bound_[ee] = h.t_m - r;
      seeds_.push_back(e / nl);
      continue;
    }
    cand_of_[ee] = static_cast<int>(cand_e_.size());
    cand_e_.push_back(e);
    cand_t_.push_back(h.t_m);
    cand_n_.push_back(h.normal_W);
    type_r_[ee] = kObstacle;
    bound_[ee] = h.t_m - r;
    seeds_.push_back(e / nl);
  }
  rays_.clear();
  ray_e_.clear();
}

void BeamTyre::clear_stale(const ColumnWindow& old_w, const ColumnWindow& new_w, int d) {
  const std::uint32_t now = ++eval_count_;
  new_w.for_each_column([&](int i) { stamp_[d][static_cast<std::size_t>(i)] = now; });
  const int nl = p_.n_lat;
  old_w.for_each_column([&](int i) {
    if (stamp_[d][static_cast<std::size_t>(i)] == now) return;
    const auto base = static_cast<std::size_t>(i * nl);
    std::fill_n(u_[d].begin() + static_cast<long>(base), nl, 0.0);
    std::fill_n(f_[d].begin() + static_cast<long>(base), nl, 0.0);
  });
}

void BeamTyre::solve_radial(double dt_s) {
  DirectionStiffness s = s_[2];
  const bool damped = p_.damping_r_Nspm > 0.0 && dt_s > 0.0;
  const double cdt = damped ? p_.damping_r_Nspm / dt_s : 0.0;
  s.k_0 += cdt;
  if (s.k_0 != k0_eff_) {
    k0_eff_ = s.k_0;
    halo_eff_ = halo_columns(s, p_.green_tol, p_.n_circ);
  }
  if (damped) seeds_.insert(seeds_.end(), live_cols_.begin(), live_cols_.end());
  old_win_[2] = win_[2];
  win_[2].build(seeds_, halo_eff_);
  clear_stale(old_win_[2], win_[2], 2);
  const int nl = p_.n_lat;
  if (damped) {
    win_[2].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        rhs_[base + j] = cdt * u_commit_[2][base + j];
    });
  }
  NodeSpec spec{type_r_.data(), bound_.data(), damped ? rhs_.data() : nullptr, active_r_.data(),
                soil_.get()};
  const SolveStats st =
      net_.solve(s, win_[2], spec, u_[2].data(), f_[2].data(), p_.solve_tol_m, p_.max_sweeps);
  if (!st.converged) {
    std::ostringstream m;
    m << "beam tyre: radial contact solve did not converge in " << st.sweeps
      << " sweeps (last change " << st.last_change_m << " m, " << cand_e_.size()
      << " candidate elements)";
    throw std::runtime_error(m.str());
  }
  res_.window_columns = win_[2].columns();
  res_.sweeps = st.sweeps;
  for (int e : contact_list_) contact_flag_[static_cast<std::size_t>(e)] = 0;
  contact_list_.clear();
  for (int e : cand_e_) {
    const auto ee = static_cast<std::size_t>(e);
    if (active_r_[ee]) {
      contact_list_.push_back(e);
      contact_flag_[ee] = 1;
      if (soil_) soil_state_[ee] = soil_->state(e, u_[2][ee]);
    }
  }
}

void BeamTyre::sum_wrench(const RimPose& pose) {
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  // Sums over chunks of parallel::kSumChunk contact elements, each in element order,
  // then the chunk sums in chunk order (one chunk: the plain serial loop).
  struct Sums {
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
    Eigen::Vector3d cop = Eigen::Vector3d::Zero(), nsum = Eigen::Vector3d::Zero();
    double wsum = 0.0;
    double dmax = 0.0;
  };
  const long n_contact = static_cast<long>(contact_list_.size());
  const long n_chunks = std::max(1L, (n_contact + parallel::kSumChunk - 1) / parallel::kSumChunk);
  std::vector<Sums> partial(static_cast<std::size_t>(n_chunks));
  parallel::for_each(n_chunks, n_chunks > 1, [&](long ch) {
    Sums& p = partial[static_cast<std::size_t>(ch)];
    const long k1 = std::min(n_contact, (ch + 1) * parallel::kSumChunk);
    for (long k = ch * parallel::kSumChunk; k < k1; ++k) {
      const int e = contact_list_[static_cast<std::size_t>(k)];
      p.dmax = std::max(p.dmax, -u_[2][static_cast<std::size_t>(e)]);
      add_wrench_term(pose, y_C, e, p.F, p.M, p.cop, p.nsum, p.wsum);
    }
  });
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
  if (!F.allFinite() || !M.allFinite()) {
    throw std::runtime_error("beam tyre: non-finite rim wrench (check stiffnesses and ground)");
  }
  res_.F_W = F;
  res_.M_W = M;
  res_.sinkage_m = 0.0;
  res_.rim_sinkage_m = -1e300;
  if (soil_) {
    double sw = 0.0, ss = 0.0;
    for (int e : contact_list_) {
      const auto ee = static_cast<std::size_t>(e);
      const SoilContact::ElementState& st = soil_state_[ee];
      sw += st.normal_N;
      ss += st.normal_N * st.sinkage_m;
      // The rim point on this ray lies a beam length (r_ref + u_r - r_rim) above the tip.
      const double beam = p_.r_ref_m + u_[2][ee] - p_.r_rim_m;
      res_.rim_sinkage_m = std::max(res_.rim_sinkage_m, st.sinkage_m - beam * -soil_->e_rz(e));
    }
    if (sw > 0.0) res_.sinkage_m = ss / sw;
  }
  res_.max_deflection_m = dmax;
  sum_patch(pose, cop, nsum, wsum);
}

void BeamTyre::add_wrench_term(const RimPose& pose, const Eigen::Vector3d& y_C, int e,
                               Eigen::Vector3d& F, Eigen::Vector3d& M, Eigen::Vector3d& cop,
                               Eigen::Vector3d& nsum, double& wsum) const {
  const auto ee = static_cast<std::size_t>(e);
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  const Eigen::Vector3d& n = cand_n_[static_cast<std::size_t>(cand_of_[ee])];
  const double N = -f_[2][ee] / std::max(0.2, std::abs(n.dot(er)));
  const Eigen::Vector3d Fe = N * n + f_[0][ee] * et + f_[1][ee] * ez;
  const Eigen::Vector3d arm =
      zlat_[static_cast<std::size_t>(e % p_.n_lat)] * y_C + (p_.r_ref_m + u_[2][ee]) * er;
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
  const Eigen::Vector3d& F = res_.F_W;
  const Eigen::Vector3d& M = res_.M_W;
  ContactPatch& pc = res_.patch;
  pc = ContactPatch{};
  pc.n_contact = static_cast<int>(contact_list_.size());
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
  res_.R_WH.col(0) = x_H;
  res_.R_WH.col(1) = y_H;
  res_.R_WH.col(2) = n;
  res_.F_H = res_.R_WH.transpose() * F;
  res_.M_H = res_.R_WH.transpose() * (M + (pose.p_W - pc.p_cop_W).cross(F));
  pc.load_N = F.dot(n);
  pc.loaded_radius_m = wsum > 0.0 ? (pc.p_cop_W - pose.p_W).norm() : p_.r_ref_m;
  if (!contact_list_.empty()) {
    const long n_contact = static_cast<long>(contact_list_.size());
    const long n_chunks = (n_contact + parallel::kSumChunk - 1) / parallel::kSumChunk;
    // Extent per chunk, then over the chunks (min / max do not depend on the order).
    std::vector<std::array<double, 4>> ext(static_cast<std::size_t>(n_chunks),
                                           {1e300, -1e300, 1e300, -1e300});
    parallel::for_each(n_chunks, n_chunks > 1, [&](long ch) {
      std::array<double, 4>& b = ext[static_cast<std::size_t>(ch)];
      const long k1 = std::min(n_contact, (ch + 1) * parallel::kSumChunk);
      for (long k = ch * parallel::kSumChunk; k < k1; ++k) {
        const int e = contact_list_[static_cast<std::size_t>(k)];
        const auto ee = static_cast<std::size_t>(e);
        Eigen::Vector3d er, et, ez;
        frame_W(e, er, et, ez);
        const Eigen::Vector3d q = zlat_[static_cast<std::size_t>(e % p_.n_lat)] * y_C +
                                  (p_.r_ref_m + u_[2][ee]) * er + pose.p_W - pc.p_cop_W;
        const double x = q.dot(x_H), y = q.dot(y_H);
        b[0] = std::min(b[0], x);
        b[1] = std::max(b[1], x);
        b[2] = std::min(b[2], y);
        b[3] = std::max(b[3], y);
      }
    });
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const std::array<double, 4>& b : ext) {
      xlo = std::min(xlo, b[0]);
      xhi = std::max(xhi, b[1]);
      ylo = std::min(ylo, b[2]);
      yhi = std::max(yhi, b[3]);
    }
    pc.length_m = xhi - xlo + p_.h_circ_m();
    pc.width_m = yhi - ylo + p_.h_lat_m();
  }
}

// dQ/dq from the contact set's stiffness A'_CC (see BeamJacobian) and the local ground
// plane of each contact ray: with penetration d = r_ref - t along the ray from o in
// direction dir, t = (c - n.o) / (n.dir) gives dd/do = n / (n.dir) and
// dd/ddir = t n / (n.dir), ddir/dphi = y_C x dir.
void BeamTyre::jacobian(const RimPose& pose, BeamJacobian& jac) {
  jac = BeamJacobian{};
  if (soil_) {
    jacobian_soil(pose, jac);
    if (law_) law_->add_jacobian(*tangential_, jac.dQ_dq, jac.dQ_dv);
    return;
  }
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  // All four columns in two passes over the contact set. b_e = dd_e/dq (4 per
  // element); only contact elements' entries are read (neighbours are gated by
  // contact_flag_), so the scratch needs no reset.
  double* const b = jac_b_.data();
  const long n_contact = static_cast<long>(contact_list_.size());
  parallel::for_each(n_contact, n_contact > parallel::kSumChunk, [&](long k) {
    const int e = contact_list_[static_cast<std::size_t>(k)];
    const auto ee = static_cast<std::size_t>(e);
    const auto c = static_cast<std::size_t>(cand_of_[ee]);
    const Eigen::Vector3d& n = cand_n_[c];
    Eigen::Vector3d er, et, ez;
    frame_W(e, er, et, ez);
    const double nd = n.dot(er);
    double* be = b + 4 * ee;
    if (!(std::abs(nd) > 1e-12)) {
      be[0] = be[1] = be[2] = be[3] = 0.0;
      return;
    }
    for (int q = 0; q < 3; ++q) be[q] = n[q] / nd;
    be[3] = cand_t_[c] * n.dot(y_C.cross(er)) / nd;
  });
  // Chunked sum in a fixed order, as in sum_wrench().
  const long n_chunks = std::max(1L, (n_contact + parallel::kSumChunk - 1) / parallel::kSumChunk);
  std::vector<Eigen::Matrix4d> partial(static_cast<std::size_t>(n_chunks));
  parallel::for_each(n_chunks, n_chunks > 1, [&](long ch) {
    Eigen::Matrix4d& J = partial[static_cast<std::size_t>(ch)];
    J.setZero();
    const long k1 = std::min(n_contact, (ch + 1) * parallel::kSumChunk);
    for (long k = ch * parallel::kSumChunk; k < k1; ++k)
      add_jacobian_term(y_C, contact_list_[static_cast<std::size_t>(k)], J);
  });
  Eigen::Matrix4d J = partial[0];
  for (std::size_t ch = 1; ch < partial.size(); ++ch) J += partial[ch];
  jac.dQ_dq = J;
  if (law_) law_->add_jacobian(*tangential_, jac.dQ_dq, jac.dQ_dv);
}

// On soil (soil_contact.h) a contact element settles where the net balances the
// columns' reaction g(u, q) = -e_r,z N(s), s = z0 - (p_z + (r_ref + u) e_r,z). With the
// contact set fixed, (A'_CC + diag kappa) du/dq = -dg/dq|_u, kappa = e_r,z^2 dN/ds
// (neighbours outside the set held, as in jacobian()); then dN/dq = dN/ds ds/dq.
void BeamTyre::jacobian_soil(const RimPose& pose, BeamJacobian& jac) {
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const int nl = p_.n_lat, nc = p_.n_circ;
  const double kc = s_[2].k_c, kl = s_[2].k_l;
  double* const X = soil_jac_.data();
  for (int e : contact_list_) {
    double* xe = X + 4 * static_cast<std::size_t>(e);
    xe[0] = xe[1] = xe[2] = xe[3] = 0.0;
  }
  auto member = [&](std::size_t e) { return contact_flag_[e] != 0; };
  double xmax = 0.0;
  // A Newton Jacobian needs a few digits, not the solver tolerance.
  for (int sweep = 0; sweep < 200; ++sweep) {
    double change = 0.0;
    for (int e : contact_list_) {
      const auto ee = static_cast<std::size_t>(e);
      const int i = e / nl, j = e % nl;
      const SoilContact::ElementState& st = soil_state_[ee];
      Eigen::Vector3d er, et, ez;
      frame_W(e, er, et, ez);
      const double erz = er.z(), etz = et.z(), rt = p_.r_ref_m + u_[2][ee];
      const double dNds = st.dN_ds;
      Eigen::Vector4d rhs(0.0, 0.0, -erz * dNds, -(erz * dNds * rt * etz - etz * st.normal_N));
      const int deg = (j > 0) + (j < nl - 1);
      const double diag = k0_eff_ + 2.0 * kc + kl * deg + erz * erz * dNds;
      const auto ep = static_cast<std::size_t>(((i + 1) % nc) * nl + j);
      const auto em = static_cast<std::size_t>(((i + nc - 1) % nc) * nl + j);
      if (member(ep)) rhs += kc * Eigen::Map<const Eigen::Vector4d>(X + 4 * ep);
      if (member(em)) rhs += kc * Eigen::Map<const Eigen::Vector4d>(X + 4 * em);
      if (j > 0 && member(ee - 1)) rhs += kl * Eigen::Map<const Eigen::Vector4d>(X + 4 * (ee - 1));
      if (j < nl - 1 && member(ee + 1))
        rhs += kl * Eigen::Map<const Eigen::Vector4d>(X + 4 * (ee + 1));
      Eigen::Map<Eigen::Vector4d> xe(X + 4 * ee);
      const Eigen::Vector4d xn = rhs / diag;
      change = std::max(change, (xn - xe).cwiseAbs().maxCoeff());
      xmax = std::max(xmax, xn.cwiseAbs().maxCoeff());
      xe = xn;
    }
    if (change <= 1e-7 * xmax || change == 0.0) break;
  }
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d Jv = Eigen::Matrix4d::Zero();
  const double R = soil_->damping_Pa_s_per_m();
  int k = 0;
  for (int e : contact_list_) {
    const auto ee = static_cast<std::size_t>(e);
    const SoilContact::ElementState& st = soil_state_[ee];
    Eigen::Vector3d er, et, ez;
    frame_W(e, er, et, ez);
    const double erz = er.z(), etz = et.z(), rt = p_.r_ref_m + u_[2][ee];
    const Eigen::Map<const Eigen::Vector4d> xe(X + 4 * ee);
    Eigen::Vector4d ds = -erz * xe;
    ds[2] -= 1.0;
    ds[3] -= rt * etz;
    const Eigen::Vector4d dN = st.dN_ds * ds;
    if (law_) tangential_->set_normal_gradient(k, dN);
    ++k;
    const double yen = y_C.dot(er.cross(up)), yet = y_C.dot(et.cross(up));
    J.row(2) += dN.transpose();
    J.row(3) += rt * yen * dN.transpose() + st.normal_N * yen * xe.transpose();
    J(3, 3) += st.normal_N * rt * yet;
    if (R > 0.0 && st.loaded_area_m2 > 0.0) {
      // Viscous pressure R (-v_z) of the rim-fixed point v = v_hub + omega y_C x arm.
      const Eigen::Vector3d arm = zlat_[static_cast<std::size_t>(e % nl)] * y_C + rt * er;
      // The viscous pressure loads the element through its radial beam: the share the
      // tip passes on is k_0 / (k_0 + kappa), kappa the soil's radial stiffness.
      const double kappa = erz * erz * st.dN_ds;
      const double dN_dvz = -R * st.loaded_area_m2 * k0_eff_ / (k0_eff_ + kappa);
      const double dN_dw = dN_dvz * y_C.cross(arm).z();
      Jv(2, 2) += dN_dvz;
      Jv(2, 3) += dN_dw;
      Jv(3, 2) += rt * yen * dN_dvz;
      Jv(3, 3) += rt * yen * dN_dw;
    }
  }
  jac.dQ_dq = J;
  jac.dQ_dv = Jv;
}

void BeamTyre::add_jacobian_term(const Eigen::Vector3d& y_C, int e, Eigen::Matrix4d& J) const {
  const int nl = p_.n_lat, nc = p_.n_circ;
  const double kc = s_[2].k_c, kl = s_[2].k_l;
  const double* const b = jac_b_.data();
  const auto ee = static_cast<std::size_t>(e);
  const int i = e / nl, j = e % nl;
  // (A'_CC b)_e: neighbours outside the contact set count as held at zero.
  const int deg = (j > 0) + (j < nl - 1);
  const Eigen::Map<const Eigen::Vector4d> be(b + 4 * ee);
  Eigen::Vector4d Ab = (k0_eff_ + 2.0 * kc + kl * deg) * be;
  const int ip = i + 1 == nc ? 0 : i + 1, im = i == 0 ? nc - 1 : i - 1;  // no division
  const auto ep = static_cast<std::size_t>(ip * nl + j), em = static_cast<std::size_t>(im * nl + j);
  if (contact_flag_[ep]) Ab -= kc * Eigen::Map<const Eigen::Vector4d>(b + 4 * ep);
  if (contact_flag_[em]) Ab -= kc * Eigen::Map<const Eigen::Vector4d>(b + 4 * em);
  if (j > 0 && contact_flag_[ee - 1])
    Ab -= kl * Eigen::Map<const Eigen::Vector4d>(b + 4 * (ee - 1));
  if (j < nl - 1 && contact_flag_[ee + 1])
    Ab -= kl * Eigen::Map<const Eigen::Vector4d>(b + 4 * (ee + 1));
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  // f_r = (A'u)_e - rhs with u_C = -d_C: df_r/dq = -A'_CC b, and N = -f_r / |n.e_r|,
  // so dN/dq = A'b / |n.e_r| - N d|n.e_r|/dq / |n.e_r|; only the spin angle turns
  // e_r (de_r/dphi = e_theta), and only above the 0.2 floor does |n.e_r| vary.
  const Eigen::Vector3d& n = cand_n_[static_cast<std::size_t>(cand_of_[ee])];
  const double nd = n.dot(er), and_ = std::max(0.2, std::abs(nd));
  const double N = -f_[2][ee] / and_;
  Eigen::Vector4d dN = Ab / and_;
  if (std::abs(nd) > 0.2) dN[3] -= N * n.dot(et) / nd;
  // The lever arm (r_ref + u_r) e_r turns with phi and shortens with the
  // penetration: d arm/dq = -b e_r (+ (r_ref + u_r) e_theta for phi). Torque about
  // y_C: T = y_C . (arm x F); the lateral part z_j y_C of the arm drops out.
  const double rt = p_.r_ref_m + u_[2][ee];
  const Eigen::Vector3d arm = zlat_[static_cast<std::size_t>(j)] * y_C + rt * er;
  const double yan = y_C.dot(arm.cross(n));  // d T / d N
  const double yen = y_C.dot(er.cross(n));
  const double ytn = y_C.dot(et.cross(n));
  J.topRows<3>() += n * dN.transpose();
  J.row(3) += yan * dN.transpose() - (N * yen) * be.transpose();
  J(3, 3) += N * rt * ytn;
}

const BeamResult& BeamTyre::evaluate(const RimPose& pose, const contact::Ground& ground,
                                     double dt_s, BeamJacobian* jac) {
  if (!pose.p_W.allFinite() || !pose.R_WC.allFinite() || !std::isfinite(pose.phi_rad)) {
    throw std::runtime_error("beam tyre: non-finite rim pose");
  }
  pose_ = pose;
  cphi_ = std::cos(pose.phi_rad);
  sphi_ = std::sin(pose.phi_rad);
  dt_last_ = dt_s;
  StageClock clock(stages_);
  if (soil_) soil_->begin(dt_s);
  find_candidates(pose, ground);
  clock.lap(Stage::rays);
  solve_radial(dt_s);
  clock.lap(Stage::radial);
  res_.tangential_solves = res_.tangential_reused = 0;
  if (law_) {
    const double tangential0_s = stages_[Stage::tangential];
    tangential_->prepare(pose, dt_s);
    law_->apply(*tangential_);
    for (int d = 0; d < 2; ++d) {
      if (tangential_->solved(d)) continue;
      // Not solved this time: the direction is force free.
      tangential_->forget(d);
      old_win_[d] = win_[d];
      seeds_.clear();
      win_[d].build(seeds_, 0);
      clear_stale(old_win_[d], win_[d], d);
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
  }
  ++stages_.evaluations;
  evaluated_ = true;
  return res_;
}

void BeamTyre::commit(const RimPose& pose, const contact::Ground& ground, double dt_s) {
  if (!evaluated_ || !same_pose(pose, pose_) || dt_s != dt_last_) evaluate(pose, ground, dt_s);
  const int nl = p_.n_lat;
  // Radial: committed displacement is what the damper remembers.
  live_cols_.clear();
  if (p_.damping_r_Nspm > 0.0) {
    double umax = 0.0;
    win_[2].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        umax = std::max(umax, std::abs(u_[2][base + j]));
    });
    const double live_tol = p_.green_tol * umax;
    win_[2].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      double cmax = 0.0;
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        cmax = std::max(cmax, std::abs(u_[2][base + j]));
      const bool live = cmax > live_tol && cmax > 0.0;
      for (std::size_t j = 0; j < static_cast<std::size_t>(nl); ++j)
        u_commit_[2][base + j] = live ? u_[2][base + j] : 0.0;
      if (live) live_cols_.push_back(i);
    });
  }
  // Tangential: committed displacements for the friction law's history.
  for (int d = 0; d < 2; ++d) {
    for (int i : tcommit_cols_[d])
      std::fill_n(u_commit_[d].begin() + static_cast<long>(i) * nl, nl, 0.0);
    tcommit_cols_[d].clear();
    win_[d].for_each_column([&](int i) {
      const auto base = static_cast<std::size_t>(i * nl);
      std::copy_n(u_[d].begin() + static_cast<long>(base), nl,
                  u_commit_[d].begin() + static_cast<long>(base));
      tcommit_cols_[d].push_back(i);
    });
  }
  if (law_) law_->commit(*tangential_);
  if (soil_) {
    StageClock clock(stages_);
    const ContactPatch& pc = res_.patch;
    soil_->commit(contact_list_, u_[2].data(), std::min(pc.length_m, pc.width_m));
    clock.lap(Stage::soil);
  }
}

}  // namespace bt::beamtire

// Steady-state Magic Formula. Equation numbers: (4.E..) Pacejka, Tire and Vehicle
// Dynamics, 3rd ed. 2012, section 4.3.2; (A..) Besselink, Schmeitz & Pacejka 2010,
// appendix ("TNO form"); (A3.x) the book's appendix 3. MF 5.2 (PAC2002) is evaluated as
// the special case the 6.1 equations reduce to when the 6.x coefficients are zero, with
// the 5.2-only terms (PHY3, LGAX/LGAY/LGAZ, PTX/PTY relaxation, 5.2 Mz and My) added
// where the 5.2 equations differ.
#include "magicformula/mf_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "magicformula/mf_eval_state.h"

namespace bt::mf {

MfModel::MfModel(MfParams params) : p_(std::move(params)) {
  const double R0 = p_.UNLOADED_RADIUS;
  const double Fz0 = p_.FNOMIN;
  const double Cz0 = p_.VERTICAL_STIFFNESS;
  // (A3.3) at nominal load: Cz0 = Fz0/R0 sqrt(qFz1^2 + 4 qFz2) gives qFz1 when the file
  // leaves it out (MF-Tyre derives it the same way).
  qfz1_ = p_.Q_FZ1;
  if (qfz1_ == 0.0) {
    const double r = Cz0 * R0 / Fz0;
    qfz1_ = std::sqrt(std::max(r * r - 4.0 * p_.Q_FZ2, 0.0));
  }
  // MF 5.2 contact length: the MF-Tyre 5.2 defaults from the dimensionless stiffness.
  qa1_ = p_.Q_A1;
  qa2_ = p_.Q_A2;
  if (qa1_ == 0.0 && qa2_ == 0.0) {
    const double y = std::log10(R0 * Cz0 / Fz0);
    qa1_ = -0.0388 * y * y * y + 0.2509 * y * y - 0.6283 * y + 0.6279;
    qa2_ = 1.693 * qa1_ * qa1_;
  }
}

double MfModel::free_radius_m(double omega_radps) const {
  // (A3.1): centrifugal growth of the free radius.
  const double w = omega_radps * p_.UNLOADED_RADIUS / p_.LONGVL;
  return p_.UNLOADED_RADIUS * (p_.Q_RE0 + p_.Q_V1 * w * w);
}

double MfModel::effective_rolling_radius_m(double Fz_N, double omega_radps, double p_Pa) const {
  // The evaluation's law at the evaluation's clamps: load in [0, FZMAX], pressure in
  // [PRESMIN, PRESMAX] (beyond FZMAX the law is not meant to be used and would turn
  // negative at large loads).
  const MfParams& p = p_;
  const double pr = std::clamp(p_Pa > 0.0 ? p_Pa : p.INFLPRES, p.PRESMIN, p.PRESMAX);
  const double dpi = p.has_pressure_model() ? (pr - p.NOMPRES) / p.NOMPRES : 0.0;
  const double Cz = p.VERTICAL_STIFFNESS * (1.0 + p.PFZ1 * dpi);
  const double fz = std::min(std::max(Fz_N, 0.0), p.FZMAX);
  return free_radius_m(omega_radps) -
         stages::rolling_radius_drop_m(p, fz, Cz, std::atan(p.BREFF * fz / p.FNOMIN));
}

double MfModel::pure_fx_N(const MfInput& in, const MfOptions& opt) const {
  MfDetail d;
  evaluate(in, opt, &d);
  return d.Fx0_N;
}

double MfModel::pure_fy_N(const MfInput& in, const MfOptions& opt) const {
  MfDetail d;
  evaluate(in, opt, &d);
  return d.Fy0_N;
}

MfOutput MfModel::evaluate(const MfInput& in, const MfOptions& opt) const {
  return evaluate(in, opt, nullptr);
}

MfOutput MfModel::evaluate(const MfInput& in, const MfOptions& opt, MfDetail* detail) const {
  return evaluate_impl<true>(in, opt, detail);
}

MfOutput MfModel::evaluate_forces(const MfInput& in, const MfOptions& opt) const {
  return evaluate_impl<false>(in, opt, nullptr);
}

namespace {

// The outputs of lane i (USE_MODE 0/1/2: only the channels the mode names are
// evaluated, the others are 0).
template <int W>
void write_output(const MfParams& p, const stages::EvalConfig& c, const stages::EvalState<W>& s,
                  int i, MfOutput& o) {
  const MfSlipForces use = p.use_mode.slip;
  const bool lon = use != MfSlipForces::none && use != MfSlipForces::lateral;
  const bool lat = use != MfSlipForces::none && use != MfSlipForces::longitudinal;
  const double ms = c.ms;
  o.Fx_N = lon ? s.Fx[i] : 0.0;
  o.Fy_N = lat ? ms * s.Fy[i] : 0.0;
  o.Mx_Nm = lat ? ms * s.Mx[i] : 0.0;
  o.My_Nm = lon ? s.My[i] : 0.0;
  o.Mz_Nm = lat ? ms * s.Mz[i] : 0.0;
  o.Re_m = s.Re[i];
  o.rho_m = s.rho[i];
  o.Rl_m = s.Rl[i];
  o.a_m = s.a[i];
  o.b_m = s.b[i];
  o.t_m = s.t[i];
  o.Mzr_Nm = ms * s.Mzr[i];
  o.mux = s.mux[i];
  o.muy = s.muy[i];
  o.Kxk_N = s.Kxk[i];
  o.Kya_Nprad = s.Kya[i];
  o.Cx_Npm = s.Cxs[i];
  o.Cy_Npm = s.Cys[i];
  o.Cz_Npm = s.Cz[i];
  o.sigmax_m = s.sigx[i];
  o.sigmay_m = s.sigy[i];
  o.omega_used_radps = s.omega[i];
  o.Fz_used_N = s.Fz[i];
  o.kappa_used = s.kappa[i];
  o.alpha_used_rad = ms * s.alpha[i];
  o.gamma_used_rad = ms * s.gamma[i];
  o.p_used_Pa = s.press[i];
}

void write_detail(const MfParams& p, const stages::EvalConfig& c, const stages::EvalState<1>& s,
                  MfDetail& d) {
  const double ms = c.ms;
  d.Fx0_N = s.Fx0[0];
  d.Fy0_N = ms * s.Fy0[0];
  d.Gxa = s.Gxa[0];
  d.Gyk = s.Gyk[0];
  d.SVyk_N = ms * s.SVyk[0];
  d.Bx = s.Bx[0];
  d.Cx = p.PCX1 * p.LCX;
  d.Dx_N = s.Dx[0];
  d.Ex = s.Ex[0];
  d.SHx = s.SHx[0];
  d.SVx_N = s.SVx[0];
  d.By = s.By[0];
  d.Cy = p.PCY1 * p.LCY;
  d.Dy_N = s.Dy[0];
  d.Ey = s.Ey[0];
  d.SHy = s.SHy[0];
  d.SVy_N = s.SVy[0];
  d.Kyg0_N = s.Kyg0[0];
  d.Mzr_pure_Nm = ms * s.Dr[0] * std::cos(s.Cr[0] * std::atan(s.Br[0] * s.ar[0])) *
                  s.cos_alpha_p[0] * s.smooth[0];
  d.phi_1pm = s.phi[0];
  for (int k = 0; k < 9; ++k) d.zeta[k] = s.zeta[k][0];
  d.low_speed_factor = s.smooth[0];
}

// All stages over W points; geometry (deflection, loaded radius, Cz, patch) optional.
template <int W>
void run_stages(const MfModel& m, const stages::EvalConfig& c, const MfInput* in, bool geometry,
                stages::EvalState<W>& s) {
  const MfParams& p = m.params();
  stages::inputs_and_limits<W>(p, c, in, s);
  stages::spin_and_rolling_radius<W>(m, c, s);
  stages::turn_slip<W>(p, c, s);
  stages::pure_fx0<W>(p, c, s);
  stages::pure_fy0<W>(p, c, s);
  stages::combined_slip<W>(p, c, s);
  stages::aligning_moment<W>(p, c, s);
  stages::overturning_and_rolling_moments<W>(p, c, s);
  if (geometry) {
    stages::vertical_geometry<W>(m, c, s);
  } else {
    for (int i = 0; i < W; ++i) {
      s.rho[i] = s.Cz[i] = s.a[i] = s.b[i] = 0.0;
      s.Rl[i] = s.Romega[i];
    }
  }
  stages::carcass_and_relaxation<W>(p, c, s);
}

}  // namespace

template <bool kGeometry>
MfOutput MfModel::evaluate_impl(const MfInput& in, const MfOptions& opt, MfDetail* detail) const {
  const stages::EvalConfig c = stages::make_config(p_, opt);
  stages::EvalState<1> s;
  run_stages<1>(*this, c, &in, kGeometry, s);
  MfOutput o;
  write_output<1>(p_, c, s, 0, o);
  if (detail) write_detail(p_, c, s, *detail);
  return o;
}

void MfModel::evaluate_batch(const MfInput* in, std::size_t n, MfOutput* out,
                             const MfOptions& opt) const {
  constexpr int W = stages::kBatchLanes;
  const stages::EvalConfig c = stages::make_config(p_, opt);
  stages::EvalState<W> s;
  MfInput block[W];
  for (std::size_t b = 0; b < n; b += W) {
    // The last block is padded with its last point, so every point takes the same path.
    const std::size_t m = std::min<std::size_t>(W, n - b);
    for (std::size_t i = 0; i < W; ++i) block[i] = in[b + std::min(i, m - 1)];
    run_stages<W>(*this, c, block, true, s);
    for (std::size_t i = 0; i < m; ++i) write_output<W>(p_, c, s, static_cast<int>(i), out[b + i]);
  }
}

}  // namespace bt::mf

// Stages of the steady-state evaluation up to the combined-slip forces: inputs and
// limits, spin and effective rolling radius, turn slip, pure Fx0, pure Fy0, combined
// slip. Equation numbers: (4.E..) Pacejka 2012 section 4.3.2; (A..) Besselink, Schmeitz
// & Pacejka 2010 ("TNO form"); turn slip: the book's section 4.3.3.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "magicformula/mf_eval_state.h"
#include "magicformula/mf_lane_math.h"

namespace bt::mf::stages {
namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

EvalConfig make_config(const MfParams& p, const MfOptions& opt) {
  EvalConfig c;
  c.v52 = p.version == MfVersion::mf52;
  c.limits = opt.limits;
  // USE_MODE (mf_params.h): which slip forces; 5 turns the turn-slip factors on.
  const MfSlipForces use = p.use_mode.slip;
  c.combined = use == MfSlipForces::combined || use == MfSlipForces::combined_turn_slip;
  c.turn_slip = opt.turn_slip || use == MfSlipForces::combined_turn_slip;
  c.book_slip = opt.book_slip;
  // Mirroring: a tyre mounted on the other side than it was fitted on sees alpha,
  // gamma and turn slip reversed, and returns Fy, Mx, Mz reversed.
  bool mirror = false;
  if (opt.mount == MfOptions::Mount::left) mirror = p.side == TyreSide::right;
  if (opt.mount == MfOptions::Mount::right) mirror = p.side == TyreSide::left;
  if (p.use_mode.mirrored) mirror = !mirror;  // negative 5.x USE_MODE
  c.ms = mirror ? -1.0 : 1.0;
  c.Fz0p = p.LFZO * p.FNOMIN;  // (4.E1)
  return c;
}

// Low-speed model and [*_RANGE] clamps of one point.
template <int W>
static void limit_point(const MfParams& p, EvalState<W>& s, int i, double tan_alpha) {
  const double vxlow = p.VXLOW;
  const double Vx = s.Vx[i];
  if (std::abs(Vx) < vxlow) {
    // Low-speed model: slip is scaled linearly toward standstill, the shifts (which
    // would give forces at zero slip) fade smoothly with a cosine ramp.
    const double r = std::abs(Vx) / vxlow;
    s.kappa[i] *= r;
    s.phit[i] *= r;
    s.smooth[i] = 0.5 * (1.0 - std::cos(kPi * r));
  }
  // Side slip fades when the whole contact speed is below VXLOW.
  const double vsum = std::abs(Vx) + std::abs(tan_alpha * Vx);
  if (vsum < vxlow) s.alpha[i] *= vsum / vxlow;
  s.alpha[i] = std::clamp(s.alpha[i], p.ALPMIN, p.ALPMAX);
  s.gamma[i] = std::clamp(s.gamma[i], p.CAMMIN, p.CAMMAX);
  s.kappa[i] = std::clamp(s.kappa[i], p.KPUMIN, p.KPUMAX);
  s.press[i] = std::clamp(s.press[i], p.PRESMIN, p.PRESMAX);
  // Above FZMAX the load is clamped. Below FZMIN it is not raised (that would put
  // force on an unloaded tyre); MF-Tyre instead floors the Mz load at FZMIN and fades
  // Mx, My quadratically / linearly toward zero load.
  const double Fz = std::min(s.Fz_in[i], p.FZMAX);
  s.Fz[i] = Fz;
  s.Fz_mz[i] = Fz > 0.0 ? std::max(Fz, p.FZMIN) : 0.0;
  s.Fz_mx[i] = Fz;
  s.Fz_my[i] = Fz;
  if (std::isfinite(p.FZMIN) && p.FZMIN > 0.0 && Fz < p.FZMIN) {
    const double r = Fz / p.FZMIN;
    s.Fz_mx[i] = Fz * r * r;
    s.Fz_my[i] = Fz * r;
  }
}

template <int W>
void inputs_and_limits(const MfParams& p, const EvalConfig& c, const MfInput* in, EvalState<W>& s) {
  const double ms = c.ms;
  double raw_alpha[W], raw_tan[W];
  for (int i = 0; i < W; ++i) raw_alpha[i] = ms * in[i].alpha_rad;
  if (c.limits) lanes::tan<W>(raw_alpha, raw_tan);
  for (int i = 0; i < W; ++i) {
    const MfInput& x = in[i];
    s.Fz_in[i] = std::max(x.Fz_N, 0.0);
    s.Vx[i] = x.Vx_mps;
    s.kappa_in[i] = x.kappa;
    s.omega_in[i] = x.omega_radps;
    s.kappa[i] = x.kappa;
    s.alpha[i] = ms * x.alpha_rad;
    s.gamma[i] = ms * x.gamma_rad;
    s.phit[i] = ms * x.phit_1pm;
    s.press[i] = x.p_Pa > 0.0 ? x.p_Pa : p.INFLPRES;
    s.Fz[i] = s.Fz_mz[i] = s.Fz_mx[i] = s.Fz_my[i] = s.Fz_in[i];
    s.smooth[i] = 1.0;
    if (c.limits) limit_point(p, s, i, raw_tan[i]);
    // The turn-slip input is per unit forward distance (-psi_dot/Vx); the equations
    // take it per unit contact speed, -psi_dot/Vc = phit cos(alpha).
    if (s.phit[i] != 0.0) s.phit[i] *= std::cos(s.alpha[i]);
  }

  // Basic quantities.
  const double V0 = p.LONGVL;
  lanes::tan<W>(s.alpha, s.tan_alpha);
  double gsin[W];
  if (c.book_slip) lanes::sin<W>(s.gamma, gsin);
  for (int i = 0; i < W; ++i) {
    const double Fz = s.Fz[i];
    s.dfz[i] = (Fz - c.Fz0p) / c.Fz0p;                              // (4.E2a)
    s.dpi[i] = c.v52 ? 0.0 : (s.press[i] - p.NOMPRES) / p.NOMPRES;  // (4.E2b)
    const double absVx = std::abs(s.Vx[i]);
    const double Vsx = -s.kappa[i] * absVx;     // (4.E5)
    const double Vsy = s.tan_alpha[i] * absVx;  // (4.E3)
    const double Vs = std::sqrt(Vsx * Vsx + Vsy * Vsy);
    s.Vc[i] = std::sqrt(s.Vx[i] * s.Vx[i] + Vsy * Vsy);
    s.cos_alpha_p[i] = s.Vx[i] / (s.Vc[i] + kEps);  // cos(alpha'), (4.E6)
    // Slip measures: TNO uses alpha and gamma directly; the book alpha* = tan(alpha)
    // sgn(Vcx), gamma* = sin(gamma) (4.E3, 4.E4).
    s.as[i] = c.book_slip ? s.tan_alpha[i] * sgn(s.Vx[i]) : s.alpha[i];
    s.gs[i] = c.book_slip ? gsin[i] : s.gamma[i];
    // Friction scaling (4.E7); the digressive factor (4.E8) with A_mu = 1, the value
    // with which MF-Tyre evaluates lambda'_mu (TNO form; the book suggests 10).
    s.lmux_s[i] = p.LMUX / (1.0 + p.LMUV * Vs / V0);
    s.lmuy_s[i] = p.LMUY / (1.0 + p.LMUV * Vs / V0);
    // MF 5.2 camber scalings (gamma_x, gamma_y, gamma_z); 1 in 6.x files.
    // Book slip: gamma* = sin(gamma) enters only the equations the book writes with
    // gamma* (Fy0, Kya, the Mz shifts, Et, Dr, combined-slip weights). It does not enter
    // mu_x (4.E13 has gamma^2), nor the equations evaluated in their TNO form (Bt A58,
    // Dt A60, s A56, Mx, My), which the TNO manual writes with gamma itself. gx, gz: the
    // plain-gamma (TNO) forms; gy, gzs: the gamma* forms.
    const double gamma = s.gamma[i], gs = s.gs[i];
    s.gx[i] = c.v52 ? gamma * p.LGAX : gamma;
    s.gy[i] = c.v52 ? gs * p.LGAY : gs;
    s.gzs[i] = c.v52 ? gs * p.LGAZ : gs;
    s.gz[i] = c.v52 ? gamma * p.LGAZ : gamma;
    s.Cz_p[i] = p.VERTICAL_STIFFNESS * (1.0 + p.PFZ1 * s.dpi[i]);
  }
}

template <int W>
void spin_and_rolling_radius(const MfModel& m, const EvalConfig&, EvalState<W>& s) {
  const MfParams& p = m.params();
  const double R0 = p.UNLOADED_RADIUS, V0 = p.LONGVL;
  // At the load the formulas use (above FZMAX the clamped one: the radius law is not
  // meant for arbitrary loads and would turn negative).
  double arg[W], at[W];
  for (int i = 0; i < W; ++i) arg[i] = p.BREFF * s.Fz[i] / p.FNOMIN;
  lanes::atan<W>(arg, at);
  for (int i = 0; i < W; ++i) {
    const double re_load = rolling_radius_drop_m(p, s.Fz[i], s.Cz_p[i], at[i]);
    double omega = s.omega_in[i];
    if (omega != 0.0) {
      s.Romega[i] = m.free_radius_m(omega);
      s.Re[i] = s.Romega[i] - re_load;
    } else {
      // Not given: free rolling, omega = (1 + kappa) Vx / Re. With Romega = R0 (Q_RE0 +
      // Q_V1 (omega R0/V0)^2) that is Re = A + B / Re^2, solved by Newton's method from
      // Re = A (B is the small centrifugal term: one or two steps).
      const double A = R0 * p.Q_RE0 - re_load;
      const double w = R0 * (1.0 + s.kappa_in[i]) * s.Vx[i] / V0;
      const double B = R0 * p.Q_V1 * w * w;
      double Re = A;
      if (B != 0.0 && A > 0.0) {
        for (int k = 0; k < 20; ++k) {
          const double f = Re - A - B / (Re * Re);
          const double step = f / (1.0 + 2.0 * B / (Re * Re * Re));
          Re -= step;
          if (std::abs(step) <= 1e-15 * Re) break;
        }
      }
      omega = (1.0 + s.kappa_in[i]) * s.Vx[i] / Re;
      s.Re[i] = Re;
      s.Romega[i] = m.free_radius_m(omega);
    }
    s.omega[i] = omega;
  }
}

template <int W>
void turn_slip(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  for (int i = 0; i < W; ++i) {
    for (int k = 0; k < 9; ++k) s.zeta[k][i] = 1.0;
    s.phi[i] = 0.0;
    s.eps_g[i] = p.PECP1 * (1.0 + p.PECP2 * s.dfz[i]);  // (4.90) camber reduction
  }
  if (!c.turn_slip) return;
  const double R0 = p.UNLOADED_RADIUS;
  double sg[W];
  lanes::sin<W>(s.gamma, sg);
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i];
    s.zeta[0][i] = 0.0;
    // Spin: phi = -(psi_dot - (1 - eps_gamma) Omega sin gamma) / Vc  (4.76), with the
    // contact speed kept above VXLOW so standstill does not divide by zero.
    const double Vcp = std::max(s.Vc[i], p.VXLOW);
    const double phi = s.phit[i] + (1.0 - s.eps_g[i]) * s.omega[i] * sg[i] / Vcp;
    s.phi[i] = phi;
    const double Bxp = p.PDXP1 * (1.0 + p.PDXP2 * dfz) * cos_atan(p.PDXP3 * s.kappa[i]);  // (4.106)
    s.zeta[1][i] = cos_atan(Bxp * R0 * phi);                                              // (4.105)
    const double Byp =
        p.PDYP1 * (1.0 + p.PDYP2 * dfz) * cos_atan(p.PDYP3 * s.tan_alpha[i]);  // (4.78)
    const double r0phi = R0 * std::abs(phi);
    s.zeta[2][i] = cos_atan(Byp * (r0phi + p.PDYP4 * std::sqrt(r0phi)));  // (4.77)
    s.zeta[3][i] = cos_atan(p.PKYP1 * R0 * R0 * phi * phi);               // (4.79)
    s.zeta[5][i] = cos_atan(p.QDTP1 * R0 * phi);                          // (4.91)
    s.zeta[6][i] = cos_atan(p.QBRP1 * R0 * phi);                          // (4.102)
  }
}

template <int W>
void pure_fx0(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  // (4.E9-4.E18)
  const double Cx = p.PCX1 * p.LCX;
  double e[W], kx[W], y[W];
  for (int i = 0; i < W; ++i) e[i] = p.PKX3 * s.dfz[i];
  lanes::exp<W>(e, e);
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], dpi = s.dpi[i], gx = s.gx[i], Fz = s.Fz[i];
    double mux = (p.PDX1 + p.PDX2 * dfz) * (1.0 + p.PPX3 * dpi + p.PPX4 * dpi * dpi) *
                 (1.0 - p.PDX3 * gx * gx) * s.lmux_s[i];
    if (Fz == 0.0) mux = 0.0;
    s.mux[i] = mux;
    s.Dx[i] = mux * Fz * s.zeta[1][i];
    s.Kxk[i] =
        Fz * (p.PKX1 + p.PKX2 * dfz) * e[i] * (1.0 + p.PPX1 * dpi + p.PPX2 * dpi * dpi) * p.LKX;
    s.Bx[i] = s.Kxk[i] / plus_eps(Cx * s.Dx[i]);
    s.SHx[i] = (p.PHX1 + p.PHX2 * dfz) * p.LHX * s.smooth[i];
    s.SVx[i] = Fz * (p.PVX1 + p.PVX2 * dfz) * p.LVX * s.lmux_s[i] * s.zeta[1][i] * s.smooth[i];
    kx[i] = s.kappa[i] + s.SHx[i];
    double Ex = (p.PEX1 + p.PEX2 * dfz + p.PEX3 * dfz * dfz) * (1.0 - p.PEX4 * sgn(kx[i])) * p.LEX;
    if (c.limits) Ex = std::min(Ex, 1.0);
    s.Ex[i] = Ex;
  }
  lanes::mf_sin<W>(s.Bx, Cx, s.Ex, kx, y);
  for (int i = 0; i < W; ++i) s.Fx0[i] = s.Dx[i] * y[i] + s.SVx[i];
}

// sin(n atan(z)) over the lanes; for the common n = 2 exactly 2z / (1 + z^2).
template <int W>
static void sin_n_atan(double n, const double* z, double* y) {
  if (n == 2.0) {
    for (int i = 0; i < W; ++i) y[i] = 2.0 * z[i] / (1.0 + z[i] * z[i]);
    return;
  }
  lanes::atan<W>(z, y);
  for (int i = 0; i < W; ++i) y[i] = n * y[i];
  lanes::sin<W>(y, y);
}

// Turn-slip side-force shift SHyphi (4.E80-4.E88) as zeta4 (4.E84).
template <int W>
static void turn_slip_side_shift(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  double B[W], D[W], E[W], x[W], y[W];
  const double CHyp = p.PHYP1;  // (4.E85)
  for (int i = 0; i < W; ++i) {
    const double KyRp0 = s.Kyg0[i] / (1.0 - s.eps_g[i]);         // (4.89)
    D[i] = (p.PHYP2 + p.PHYP3 * s.dfz[i]) * sgn(s.Vx[i]);        // (4.E86)
    E[i] = c.limits ? std::min(p.PHYP4, 1.0) : p.PHYP4;          // (4.E87)
    B[i] = KyRp0 / plus_eps(CHyp * D[i] * plus_eps(s.Kya0[i]));  // (4.E88)
    x[i] = p.UNLOADED_RADIUS * s.phi[i];
  }
  lanes::mf_sin<W>(B, CHyp, E, x, y);
  for (int i = 0; i < W; ++i) {
    const double SHyp = D[i] * y[i] * sgn(s.Vx[i]);  // (4.E80)
    s.zeta[4][i] = 1.0 + SHyp - s.SVyg[i] / s.Kyap[i];
  }
}

template <int W>
void pure_fy0(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  // (4.E19-4.E30)
  const double Cy = p.PCY1 * p.LCY;
  const double Fz0p = c.Fz0p;
  // Cornering stiffness at gamma = 0 (also used by Mz' and turn slip), then (4.E25);
  // the latter reuses the former when gamma does not enter the sine (PKY5 = 0).
  double kya_lin[W], z[W], sn[W];
  for (int i = 0; i < W; ++i) {
    kya_lin[i] = p.PKY1 * Fz0p * (1.0 + p.PPY1 * s.dpi[i]) * s.zeta[3][i] * p.LKY;
    z[i] = s.Fz[i] / Fz0p / (p.PKY2 * (1.0 + p.PPY2 * s.dpi[i]));
  }
  sin_n_atan<W>(p.PKY4, z, sn);
  for (int i = 0; i < W; ++i) s.Kya0[i] = kya_lin[i] * sn[i];
  if (p.PKY5 != 0.0) {
    for (int i = 0; i < W; ++i)
      z[i] = s.Fz[i] / Fz0p / ((p.PKY2 + p.PKY5 * s.gy[i] * s.gy[i]) * (1.0 + p.PPY2 * s.dpi[i]));
    sin_n_atan<W>(p.PKY4, z, sn);
  }
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], dpi = s.dpi[i], gy = s.gy[i], Fz = s.Fz[i];
    s.Kya[i] = (p.PKY5 == 0.0 || gy == 0.0 ? s.Kya0[i] : kya_lin[i] * sn[i]) *
               (1.0 - p.PKY3 * std::abs(gy));
    s.Kyap[i] = plus_eps(s.Kya[i]);  // (4.E39)
    s.SVyg[i] = Fz * (p.PVY3 + p.PVY4 * dfz) * gy * (c.v52 ? 1.0 : p.LKYC) * s.lmuy_s[i] *
                s.zeta[2][i];  // (4.E28)
    // Camber stiffness (4.E30).
    if (c.v52) {
      s.Kyg0[i] = (p.PHY3 * s.Kya0[i] + Fz * (p.PVY3 + p.PVY4 * dfz)) * p.LGAY;
    } else {
      s.Kyg0[i] = Fz * (p.PKY6 + p.PKY7 * dfz) * (1.0 + p.PPY5 * dpi) * p.LKYC;
    }
  }
  if (c.turn_slip) turn_slip_side_shift(p, c, s);
  double ay[W], y[W];
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], dpi = s.dpi[i], gy = s.gy[i], Fz = s.Fz[i];
    double SHy = 0.0;
    if (c.v52) {
      SHy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + p.PHY3 * gy;  // MF 5.2
    } else {
      SHy = (p.PHY1 + p.PHY2 * dfz) * p.LHY +
            (s.Kyg0[i] * gy - s.SVyg[i]) / s.Kyap[i] * s.zeta[0][i] + s.zeta[4][i] -
            1.0;  // (4.E27)
    }
    SHy *= s.smooth[i];
    s.SHy[i] = SHy;
    s.SVy0[i] = Fz * (p.PVY1 + p.PVY2 * dfz) * p.LVY * s.lmuy_s[i];   // gamma-free part
    s.SVy[i] = (s.SVy0[i] * s.zeta[2][i] + s.SVyg[i]) * s.smooth[i];  // (4.E29)
    ay[i] = s.as[i] + SHy;                                            // (4.E20)
    double muy = (p.PDY1 + p.PDY2 * dfz) * (1.0 + p.PPY3 * dpi + p.PPY4 * dpi * dpi) *
                 (1.0 - p.PDY3 * gy * gy) * s.lmuy_s[i];  // (4.E23)
    if (Fz == 0.0) muy = 0.0;
    s.muy[i] = muy;
    s.Dy[i] = muy * Fz * s.zeta[2][i];  // (4.E22)
    double Ey = (p.PEY1 + p.PEY2 * dfz) *
                (1.0 + p.PEY5 * gy * gy - (p.PEY3 + p.PEY4 * gy) * sgn(ay[i])) * p.LEY;  // (4.E24)
    if (c.limits) Ey = std::min(Ey, 1.0);
    s.Ey[i] = Ey;
    s.By[i] = s.Kya[i] / plus_eps(Cy * s.Dy[i]);  // (4.E26)
  }
  lanes::mf_sin<W>(s.By, Cy, s.Ey, ay, y);
  for (int i = 0; i < W; ++i) s.Fy0[i] = s.Dy[i] * y[i] + s.SVy[i];
}

// FE_METHOD = 'YES' (PAC2002): the weighting functions are replaced by the friction
// ellipse. With the slips shifted to where the pure-slip forces vanish, kc = kappa +
// SHx + SVx/Kxk and sa = sin(alpha + SHy + SVy/Kya), and the friction used by the
// pure-slip forces, mx = |Fx0 - SVx|/Fz and my = |Fy0 - SVy|/Fz, of the peaks Dx/Fz and
// Dy/Fz, the combined forces lie on the ellipse through both peaks in the direction
// of the slip vector: Gx = |kc| / hypot(kc, mx sa Fz/Dy), Gy = |sa| / hypot(my kc Fz/Dx,
// sa). (Algebraically the Adams/Chrono form mu_c = 1/hypot(1/mu_act, tan(beta)/mu_max),
// tan(beta) = |sa|/|kc|, written to stay finite at zero slip.)
template <int W>
static void friction_ellipse(EvalState<W>& s, int i) {
  const double Fz = s.Fz[i];
  const double kc = s.kappa[i] + s.SHx[i] + s.SVx[i] / plus_eps(s.Kxk[i]);
  const double sa = std::sin(s.as[i] + s.SHy[i] + s.SVy[i] / s.Kyap[i]);
  const double mx = Fz > 0.0 ? std::abs(s.Fx0[i] - s.SVx[i]) / Fz : 0.0;
  const double my = Fz > 0.0 ? std::abs(s.Fy0[i] - s.SVy[i]) / Fz : 0.0;
  const double mxmax = Fz > 0.0 ? std::abs(s.Dx[i]) / Fz : 0.0;
  const double mymax = Fz > 0.0 ? std::abs(s.Dy[i]) / Fz : 0.0;
  const double hx = std::hypot(kc, mymax > 0.0 ? mx * sa / mymax : 0.0);
  const double hy = std::hypot(mxmax > 0.0 ? my * kc / mxmax : 0.0, sa);
  s.Gxa[i] = hx > 0.0 ? std::abs(kc) / hx : 1.0;
  s.Gyk[i] = hy > 0.0 ? std::abs(sa) / hy : 1.0;
  s.SVyk[i] = 0.0;
}

template <int W>
void combined_slip(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  if (!c.combined) {
    for (int i = 0; i < W; ++i) {
      s.Gxa[i] = s.Gyk[i] = 1.0;
      s.SVyk[i] = 0.0;
    }
  } else {
    // Fx (4.E50-4.E57).
    const double Cxa = p.RCX1;
    double E[W], B[W], x[W], x0[W], num[W], den[W];
    for (int i = 0; i < W; ++i) {
      E[i] = p.REX1 + p.REX2 * s.dfz[i];
      if (c.limits) E[i] = std::min(E[i], 1.0);
      B[i] = (p.RBX1 + p.RBX3 * s.gs[i] * s.gs[i]) * cos_atan(p.RBX2 * s.kappa[i]) * p.LXAL;
      x[i] = s.as[i] + p.RHX1;
      x0[i] = p.RHX1;
    }
    lanes::mf_cos<W>(B, Cxa, E, x, num);
    lanes::mf_cos<W>(B, Cxa, E, x0, den);
    for (int i = 0; i < W; ++i) s.Gxa[i] = num[i] / den[i];
    // Fy (4.E58-4.E67).
    double sv[W];
    for (int i = 0; i < W; ++i) sv[i] = p.RVY6 * s.kappa[i];
    lanes::atan<W>(sv, sv);
    for (int i = 0; i < W; ++i) sv[i] = p.RVY5 * sv[i];
    lanes::sin<W>(sv, sv);
    const double Cyk = p.RCY1;
    for (int i = 0; i < W; ++i) {
      const double dfz = s.dfz[i], as = s.as[i], gs = s.gs[i];
      const double DVyk = s.muy[i] * s.Fz[i] * (p.RVY1 + p.RVY2 * dfz + p.RVY3 * gs) *
                          cos_atan(p.RVY4 * as) * s.zeta[2][i];
      s.SVyk[i] = DVyk * sv[i] * p.LVYKA * s.smooth[i];
      const double SHyk = p.RHY1 + p.RHY2 * dfz;
      E[i] = p.REY1 + p.REY2 * dfz;
      if (c.limits) E[i] = std::min(E[i], 1.0);
      B[i] = (p.RBY1 + p.RBY4 * gs * gs) * cos_atan(p.RBY2 * (as - p.RBY3)) * p.LYKA;
      x[i] = s.kappa[i] + SHyk;
      x0[i] = SHyk;
    }
    lanes::mf_cos<W>(B, Cyk, E, x, num);
    lanes::mf_cos<W>(B, Cyk, E, x0, den);
    for (int i = 0; i < W; ++i) s.Gyk[i] = num[i] / den[i];
    if (p.friction_ellipse) {
      for (int i = 0; i < W; ++i) friction_ellipse(s, i);
    }
  }
  for (int i = 0; i < W; ++i) {
    s.Fx[i] = s.Gxa[i] * s.Fx0[i];
    s.Fy[i] = s.Gyk[i] * s.Fy0[i] + s.SVyk[i];
  }
}

#define BT_MF_INSTANTIATE(W)                                                                  \
  template void inputs_and_limits<W>(const MfParams&, const EvalConfig&, const MfInput*,      \
                                     EvalState<W>&);                                          \
  template void spin_and_rolling_radius<W>(const MfModel&, const EvalConfig&, EvalState<W>&); \
  template void turn_slip<W>(const MfParams&, const EvalConfig&, EvalState<W>&);              \
  template void pure_fx0<W>(const MfParams&, const EvalConfig&, EvalState<W>&);               \
  template void pure_fy0<W>(const MfParams&, const EvalConfig&, EvalState<W>&);               \
  template void combined_slip<W>(const MfParams&, const EvalConfig&, EvalState<W>&);
BT_MF_INSTANTIATE(1)
BT_MF_INSTANTIATE(kBatchLanes)
#undef BT_MF_INSTANTIATE

}  // namespace bt::mf::stages

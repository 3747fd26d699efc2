// Stages of the steady-state evaluation after the forces: aligning moment (4.E31-4.E49,
// combined 4.E71-4.E78; TNO form A54-A60), overturning moment (A47), rolling resistance
// (A48; MF 5.2 form for 5.2 files), carcass stiffness and relaxation lengths
// (Besselink 2010 eqs 17-19).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "magicformula/mf_eval_state.h"
#include "magicformula/mf_lane_math.h"

namespace bt::mf::stages {
namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

// Turning moment at large spin: zeta7, zeta8 (book eqs 4.93-4.103), one point.
template <int W>
static void turn_slip_moment(const MfParams& p, const EvalConfig& c, EvalState<W>& s, int i) {
  const double R0 = p.UNLOADED_RADIUS, Fz = s.Fz[i], dfz = s.dfz[i], phi = s.phi[i];
  const double Mzp_inf =
      std::max(p.QCRP1 * std::abs(s.muy[i]) * R0 * Fz * std::sqrt(Fz / c.Fz0p) * p.LMP, 1e-6);
  const double CDrp = p.QDRP1;
  const double DDrp = Mzp_inf / std::sin(0.5 * kPi * CDrp);
  const double Kzgr0 = Fz * R0 * (p.QDZ8 + p.QDZ9 * dfz) * p.LKZC;
  const double BDrp = Kzgr0 / plus_eps(CDrp * DDrp * (1.0 - s.eps_g[i]));
  const double Drp = DDrp * std::sin(CDrp * std::atan(BDrp * R0 * phi));
  const double Mzp90 =
      Mzp_inf * (2.0 / kPi) * std::atan(p.QCRP2 * R0 * std::abs(s.phit[i])) * s.Gyk[i];
  s.zeta[7][i] =
      (2.0 / kPi) * std::acos(std::clamp(Mzp90 / std::max(std::abs(Drp), 1e-12), -1.0, 1.0));
  s.zeta[8][i] = 1.0 + Drp;
}

// MF 6.x: Mz' = -t Fy', Fy' = Gyk Fy0' (4.E74) with Fy0' the pure side force at gamma =
// 0 and no turn slip (as MF-Tyre, without the low-speed fading, which the trail
// carries). It differs from Fy0 only where gamma, turn slip or that fading enter.
template <int W>
static void side_force_without_camber(const MfParams& p, const EvalConfig& c, EvalState<W>& s,
                                      double* Fy0p) {
  bool any = false;
  for (int i = 0; i < W; ++i) {
    Fy0p[i] = s.Fy0[i];
    any = any || s.gy[i] != 0.0 || c.turn_slip || s.smooth[i] != 1.0;
  }
  if (!any) return;
  const double Cy = p.PCY1 * p.LCY;
  double ay0[W], B[W], E[W], D[W], y[W];
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], dpi = s.dpi[i];
    const double SHy0 = (p.PHY1 + p.PHY2 * dfz) * p.LHY;
    ay0[i] = s.as[i] + SHy0;
    double muy0 = (p.PDY1 + p.PDY2 * dfz) * (1.0 + p.PPY3 * dpi + p.PPY4 * dpi * dpi) * s.lmuy_s[i];
    if (s.Fz[i] == 0.0) muy0 = 0.0;
    D[i] = muy0 * s.Fz[i];
    E[i] = (p.PEY1 + p.PEY2 * dfz) * (1.0 - p.PEY3 * sgn(ay0[i])) * p.LEY;
    if (c.limits) E[i] = std::min(E[i], 1.0);
    const double Kya00 = c.turn_slip ? s.Kya0[i] / s.zeta[3][i] : s.Kya0[i];
    B[i] = Kya00 / plus_eps(Cy * D[i]);
  }
  lanes::mf_sin<W>(B, Cy, E, ay0, y);
  for (int i = 0; i < W; ++i) {
    if (s.gy[i] != 0.0 || c.turn_slip || s.smooth[i] != 1.0) Fy0p[i] = D[i] * y[i] + s.SVy0[i];
  }
}

template <int W>
void aligning_moment(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN;
  const double Ct = p.QCZ1;  // (4.E41)
  const double Cy = p.PCY1 * p.LCY;
  double at[W], Bt[W], Dt[W], Et[W], w[W];
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], gz = s.gz[i], gzs = s.gzs[i];
    const double SHf = s.SHy[i] + s.SVy[i] / s.Kyap[i];                        // (4.E38)
    s.ar[i] = s.as[i] + SHf;                                                   // (4.E37)
    const double SHt = p.QHZ1 + p.QHZ2 * dfz + (p.QHZ3 + p.QHZ4 * dfz) * gzs;  // (4.E35)
    at[i] = s.as[i] + SHt;                                                     // (4.E34)
    // TNO form (A58): (1 + QBZ4 gamma + QBZ5 |gamma|); the book (4.E40) has QBZ5|g|+QBZ6 g^2.
    Bt[i] = (p.QBZ1 + p.QBZ2 * dfz + p.QBZ3 * dfz * dfz) *
            (1.0 + p.QBZ4 * gz + p.QBZ5 * std::abs(gz)) * p.LKY / s.lmuy_s[i];
    // TNO form (A60): QDZ3 gamma (the book has QDZ3 |gamma*|).
    Dt[i] = (p.QDZ1 + p.QDZ2 * dfz) * (1.0 - p.PPZ1 * s.dpi[i]) *
            (1.0 + p.QDZ3 * gz + p.QDZ4 * gz * gz) * s.Fz_mz[i] * (R0 / c.Fz0p) * p.LTR *
            s.zeta[5][i];
    w[i] = Bt[i] * Ct * at[i];
  }
  lanes::atan<W>(w, w);
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i];
    double Et_i = (p.QEZ1 + p.QEZ2 * dfz + p.QEZ3 * dfz * dfz) *
                  (1.0 + (p.QEZ4 + p.QEZ5 * s.gzs[i]) * (2.0 / kPi) * w[i]);  // (4.E44)
    if (c.limits) Et_i = std::min(Et_i, 1.0);
    Et[i] = Et_i;
    s.Br[i] = (p.QBZ9 * p.LKY / s.lmuy_s[i] + p.QBZ10 * s.By[i] * Cy) * s.zeta[6][i];  // (4.E45)
    if (c.turn_slip) turn_slip_moment(p, c, s, i);
    s.Cr[i] = s.zeta[7][i];
  }
  // Combined-slip equivalent angles, TNO form (A54, A55): atan(sqrt(tan^2 a + ...)).
  double tar[W], tat[W], ar_eq[W], at_eq[W];
  lanes::tan<W>(s.ar, tar);
  lanes::tan<W>(at, tat);
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], gzs = s.gzs[i], as = s.as[i];
    // cos(alpha*); for alpha* = alpha (|alpha| < pi/2) it follows from tan(alpha) exactly.
    const double cos_as =
        c.book_slip || std::abs(as) >= 1.5 ? std::cos(as) : cos_atan(s.tan_alpha[i]);
    s.Dr[i] = s.Fz_mz[i] * R0 *
                  ((p.QDZ6 + p.QDZ7 * dfz) * p.LRES * s.zeta[2][i] +
                   ((p.QDZ8 + p.QDZ9 * dfz) * (1.0 + p.PPZ2 * s.dpi[i]) +
                    (p.QDZ10 + p.QDZ11 * dfz) * std::abs(gzs)) *
                       gzs * p.LKZC * s.zeta[0][i]) *
                  s.lmuy_s[i] * sgn(s.Vx[i]) * cos_as +
              s.zeta[8][i] - 1.0;                                            // (4.E47)
    const double kk = c.combined ? s.Kxk[i] / s.Kyap[i] * s.kappa[i] : 0.0;  // else pure Mz
    ar_eq[i] = std::sqrt(tar[i] * tar[i] + kk * kk);
    at_eq[i] = std::sqrt(tat[i] * tat[i] + kk * kk);
  }
  lanes::atan<W>(ar_eq, ar_eq);
  lanes::atan<W>(at_eq, at_eq);
  double tcos[W];
  for (int i = 0; i < W; ++i) {
    ar_eq[i] *= sgn(s.ar[i]);
    at_eq[i] *= sgn(at[i]);
  }
  lanes::mf_cos<W>(Bt, Ct, Et, at_eq, tcos);
  double Fy0p[W] = {};
  if (!c.v52) side_force_without_camber(p, c, s, Fy0p);
  for (int i = 0; i < W; ++i) {
    // Moment arm of Fx, TNO form (A56): divided by Fz0, not Fz0'.
    const double sx =
        !c.combined
            ? 0.0
            : R0 * (p.SSZ1 + p.SSZ2 * (s.Fy[i] / Fz0) + (p.SSZ3 + p.SSZ4 * s.dfz[i]) * s.gz[i]) *
                  p.LS;
    // Residual moment (4.E75) as MF-Tyre evaluates it: without the cos(alpha') factor.
    const double Cr = s.Cr[i], Brar = s.Br[i] * ar_eq[i];
    s.Mzr[i] =
        s.Dr[i] * (Cr == 1.0 ? cos_atan(Brar) : std::cos(Cr * std::atan(Brar))) * s.smooth[i];
    s.t[i] = Dt[i] * tcos[i] * s.cos_alpha_p[i] * s.smooth[i];  // (4.E73)
    if (c.v52) {
      // MF 5.2: Mz = -t (Fy - SVyk) + Mzr + s Fx.
      s.Mz[i] = -s.t[i] * (s.Fy[i] - s.SVyk[i]) + s.Mzr[i] + sx * s.Fx[i];
    } else {
      const double Fyp = s.Gyk[i] * Fy0p[i];
      s.Mz[i] = -s.t[i] * Fyp + s.Mzr[i] + sx * s.Fx[i];  // (4.E71), (4.E72)
    }
  }
}

template <int W>
void overturning_and_rolling_moments(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN, V0 = p.LONGVL;
  // Overturning moment, TNO form (A47 / equation manual).
  double q4[W] = {}, q10[W] = {};
  if (p.QSX4 != 0.0) {
    double u[W], v[W];
    for (int i = 0; i < W; ++i) {
      const double fzr = s.Fz_mx[i] / Fz0;
      u[i] = (p.QSX6 * fzr) * (p.QSX6 * fzr);
      v[i] = p.QSX9 * s.Fy[i] / Fz0;
    }
    lanes::atan<W>(u, u);
    lanes::atan<W>(v, v);
    for (int i = 0; i < W; ++i) {
      u[i] = p.QSX5 * u[i];
      v[i] = p.QSX7 * s.gamma[i] + p.QSX8 * v[i];
    }
    lanes::cos<W>(u, u);
    lanes::sin<W>(v, v);
    for (int i = 0; i < W; ++i) q4[i] = p.QSX4 * u[i] * v[i];
  }
  if (p.QSX10 != 0.0) {
    for (int i = 0; i < W; ++i) q10[i] = p.QSX11 * (s.Fz_mx[i] / Fz0);
    lanes::atan<W>(q10, q10);
    for (int i = 0; i < W; ++i) q10[i] = p.QSX10 * q10[i] * s.gamma[i];
  }
  for (int i = 0; i < W; ++i) {
    const double Fz_mx = s.Fz_mx[i], gamma = s.gamma[i], Fy = s.Fy[i];
    s.Mx[i] =
        R0 * Fz_mx * p.LMX *
            (p.QSX1 * p.LVMX - p.QSX2 * gamma * (1.0 + p.PPMX1 * s.dpi[i]) + p.QSX3 * Fy / Fz0 +
             (p.QSX4 == 0.0 ? 0.0 : q4[i]) + (p.QSX10 == 0.0 ? 0.0 : q10[i])) +
        R0 * p.LMX *
            (Fy * (p.QSX13 + p.QSX14 * std::abs(gamma)) -
             Fz_mx * p.QSX12 * gamma * std::abs(gamma));
  }
  // Rolling resistance moment.
  double pw[W] = {}, pp[W] = {};
  if (!c.v52) {
    double x[W], e[W];
    for (int i = 0; i < W; ++i) {
      x[i] = s.Fz_my[i] / Fz0;
      e[i] = p.QSY7;
    }
    lanes::pow<W>(x, e, pw);
    if (p.QSY8 != 0.0) {
      for (int i = 0; i < W; ++i) {
        x[i] = s.press[i] / p.NOMPRES;
        e[i] = p.QSY8;
      }
      lanes::pow<W>(x, e, pp);
    }
  }
  for (int i = 0; i < W; ++i) {
    const double vr = s.Vx[i] / V0, Fx = s.Fx[i], Fz_my = s.Fz_my[i];
    const double fzy = Fz_my / Fz0;
    double My = 0.0;
    if (c.v52) {
      My = -R0 * Fz_my * p.LMY *
           (p.QSY1 + p.QSY2 * Fx / Fz0 + p.QSY3 * std::abs(vr) + p.QSY4 * vr * vr * vr * vr);
    } else {
      My = -R0 * Fz0 * p.LMY *
           (p.QSY1 + p.QSY2 * Fx / Fz0 + p.QSY3 * std::abs(vr) + p.QSY4 * vr * vr * vr * vr +
            (p.QSY5 + p.QSY6 * fzy) * s.gamma[i] * s.gamma[i]) *
           (Fz_my > 0.0 ? pw[i] * (p.QSY8 == 0.0 ? 1.0 : pp[i]) : 0.0);
    }
    // Rolling resistance opposes the rotation: its sign follows the rolling speed
    // omega*Re, with a smooth (sine) change of sign within +-VXLOW of it.
    const double vroll = s.omega[i] * s.Re[i];
    if (std::abs(vroll) < p.VXLOW) {
      My *= std::sin(0.5 * kPi * vroll / p.VXLOW);
    } else if (vroll < 0.0) {
      My = -My;
    }
    s.My[i] = My;
  }
}

template <int W>
void carcass_and_relaxation(const MfParams& p, const EvalConfig& c, EvalState<W>& s) {
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN;
  for (int i = 0; i < W; ++i) {
    const double dfz = s.dfz[i], dpi = s.dpi[i];
    double Cxs = p.LONGITUDINAL_STIFFNESS * (1.0 + p.PCFX1 * dfz + p.PCFX2 * dfz * dfz) *
                 (1.0 + p.PCFX3 * dpi);
    double Cys =
        p.LATERAL_STIFFNESS * (1.0 + p.PCFY1 * dfz + p.PCFY2 * dfz * dfz) * (1.0 + p.PCFY3 * dpi);
    double sigx = 0.0, sigy = 0.0;
    if (c.v52) {
      // MF 5.2 relaxation lengths (PTX, PTY); carcass stiffness implied by sigma = K / C
      // when the file does not give it.
      const double Fz = s.Fz[i];
      sigx = (p.PTX1 + p.PTX2 * dfz) * std::exp(-p.PTX3 * dfz) * p.LSGKP * R0 * Fz / Fz0;
      sigy = (p.PTY2 != 0.0 ? p.PTY1 * std::sin(2.0 * std::atan(Fz / (p.PTY2 * c.Fz0p))) : 0.0) *
             (1.0 - p.PKY3 * std::abs(s.gamma[i] * p.LGAY)) * R0 * p.LFZO * p.LSGAL;
      if (Cxs == 0.0 && sigx > 0.0) Cxs = std::abs(s.Kxk[i] / sigx);
      if (Cys == 0.0 && sigy > 0.0) Cys = std::abs(s.Kya[i] / sigy);
    } else {
      sigx = Cxs > 0.0 ? std::abs(s.Kxk[i] / Cxs) : 0.0;
      sigy = Cys > 0.0 ? std::abs(s.Kya[i] / Cys) : 0.0;
    }
    s.Cxs[i] = Cxs;
    s.Cys[i] = Cys;
    s.sigx[i] = sigx;
    s.sigy[i] = sigy;
  }
}

#define BT_MF_INSTANTIATE(W)                                                           \
  template void aligning_moment<W>(const MfParams&, const EvalConfig&, EvalState<W>&); \
  template void overturning_and_rolling_moments<W>(const MfParams&, const EvalConfig&, \
                                                   EvalState<W>&);                     \
  template void carcass_and_relaxation<W>(const MfParams&, const EvalConfig&, EvalState<W>&);
BT_MF_INSTANTIATE(1)
BT_MF_INSTANTIATE(kBatchLanes)
#undef BT_MF_INSTANTIATE

}  // namespace bt::mf::stages

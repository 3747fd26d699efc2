// Vertical force and geometry of the Magic Formula tyre: the MF 5.2/6.1 stiffness law
// (Pacejka 2012 eq. A3.3 / Besselink 2010), the MF 6.2 law with the camber deflection
// and the Fy coupling (MF-Tyre/MF-Swift 6.2 equation manual), the deflection-load and
// bottoming tables, the loaded radius and the contact patch (A3.5-A3.6; 6.x eqs 9-10).
#include <algorithm>
#include <cmath>
#include <limits>

#include "magicformula/mf_eval_state.h"
#include "magicformula/mf_lane_math.h"

namespace bt::mf {

double MfModel::camber_deflection_m(double Rl, double Romega, double gamma, double rho_fr) const {
  // MF 6.2 extra deflection of the cambered tyre (MF-Tyre/MF-Swift 6.2 manual).
  const double q1 = p_.Q_CAM1, q2 = p_.Q_CAM2;
  const double den = q1 * Romega + q2 * Romega * Romega;
  if (gamma == 0.0 || den == 0.0) return 0.0;
  const double ratio = (q1 * Rl + q2 * Rl * Rl) / den;
  const double rtw = (1.075 - 0.5 * p_.ASPECT_RATIO) * p_.WIDTH;  // reference tread width
  return ratio * ratio * (rtw / 8.0) * std::abs(std::tan(gamma)) -
         p_.Q_CAM3 * rho_fr * std::abs(gamma);
}

namespace stages {

// What the MF 6.2 stiffness law needs besides the deflection, per lane.
template <int W>
struct Mf62Lanes {
  double Romega[W], g[W], Fy[W], base[W], pf[W];
  double ct[W];  // reference tread width / 8 |tan(gamma)| (camber deflection)
};

// MF 6.2: the cambered tyre deflects more (rho_z = rho_fr + rho_zg) and the Fy coupling
// depends on the deflection and on the camber side force Sfyg. The tangent includes
// every term, so Newton on it converges quadratically. Force and tangent of the
// stiffness law (without bottoming and damping) at deflections rho_fr.
template <int W>
void mf62_stiffness_law(const MfModel& m, const Mf62Lanes<W>& c, const double* rho_fr, double* fz,
                        double* k, const bool* active = nullptr) {
  const MfParams& p = m.params();
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN, qfz1 = m.q_fz1();
  double x[W], rho[W], drho[W], pw[W];
  for (int i = 0; i < W; ++i) {
    const double Romega = c.Romega[i], g = c.g[i];
    const double Rl = Romega - rho_fr[i];
    rho[i] = rho_fr[i];
    drho[i] = 1.0;
    const double den = p.Q_CAM1 * Romega + p.Q_CAM2 * Romega * Romega;
    if (g != 0.0 && den != 0.0) {
      const double ratio = (p.Q_CAM1 * Rl + p.Q_CAM2 * Rl * Rl) / den;
      const double dratio = -(p.Q_CAM1 + 2.0 * p.Q_CAM2 * Rl) / den;
      rho[i] += ratio * ratio * c.ct[i] - p.Q_CAM3 * rho_fr[i] * std::abs(g);
      drho[i] += 2.0 * ratio * dratio * c.ct[i] - p.Q_CAM3 * std::abs(g);
    }
    rho[i] = std::max(rho[i], 1e-12);
    x[i] = rho[i] / R0;
  }
  if (p.Q_FCY2 == 0.0) {
    for (int i = 0; i < W; ++i) pw[i] = 1.0;
  } else {
    double e[W];
    for (int i = 0; i < W; ++i) e[i] = p.Q_FCY2;
    if constexpr (W == 1) {
      lanes::pow<W>(x, e, pw);
    } else {
      // Groups of four lanes whose Newton iteration has stopped are skipped.
      for (int j = 0; j < W; j += 4) {
        const bool any = !active || active[j] || active[j + 1] || active[j + 2] || active[j + 3];
        if (any) lanes::pow<4>(x + j, e + j, pw + j);
      }
    }
  }
  for (int i = 0; i < W; ++i) {
    const double Romega = c.Romega[i], g = c.g[i];
    const double rr = (Romega - rho_fr[i]) / Romega;
    const double Sfyg = (p.Q_FYS1 + p.Q_FYS2 * rr + p.Q_FYS3 * rr * rr) * g;
    const double dSfyg = -(p.Q_FYS2 + 2.0 * p.Q_FYS3 * rr) / Romega * g;
    const double dpw = p.Q_FCY2 * pw[i] / rho[i] * drho[i];
    const double fy = pw[i] * p.Q_FCY * (c.Fy[i] - Sfyg) / Fz0;
    const double dfy = (dpw * (c.Fy[i] - Sfyg) - pw[i] * dSfyg) * p.Q_FCY / Fz0;
    const double fcorr = (c.base[i] - fy * fy) * c.pf[i];
    const double dfcorr = -2.0 * fy * dfy * c.pf[i];
    const double gl = qfz1 * x[i] + p.Q_FZ2 * x[i] * x[i];
    const double dgl = (qfz1 + 2.0 * p.Q_FZ2 * x[i]) / R0 * drho[i];
    fz[i] = fcorr * gl * Fz0;
    k[i] = (dfcorr * gl + fcorr * dgl) * Fz0;
  }
}

namespace {

// Bottoming (the rim meets the road through the compressed tyre), damping on
// d(rho)/dt and the clip at zero, added to the stiffness law's fz and k.
MfVerticalOutput finish_vertical(const MfModel& m, double rho_fr, double Romega_m, double rate_mps,
                                 double fz, double k) {
  const MfParams& p = m.params();
  if (!p.bottoming_table_m.empty()) {
    const auto& x = p.bottoming_table_m;
    const auto& y = p.bottoming_load_N;
    if (rho_fr > x.front()) {
      std::size_t i = 1;
      while (i + 1 < x.size() && x[i] < rho_fr) ++i;
      const double kb = (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
      fz += y[i - 1] + kb * (rho_fr - x[i - 1]);
      k += kb;
    }
  } else if (p.BOTTOM_STIFF > 0.0 && p.RIM_RADIUS > 0.0) {
    const double Rl = Romega_m - rho_fr;
    const double pen = p.RIM_RADIUS + p.BOTTOM_OFFST - Rl;
    if (pen > 0.0) {
      fz += p.BOTTOM_STIFF * pen;
      k += p.BOTTOM_STIFF;
    }
  }
  fz += p.VERTICAL_DAMPING * rate_mps;
  MfVerticalOutput out;
  out.Fz_N = std::max(fz, 0.0);
  out.stiffness_Npm = k;
  return out;
}

}  // namespace
}  // namespace stages

MfVerticalOutput MfModel::vertical_force(const MfVerticalInput& in) const {
  const MfParams& p = p_;
  const double R0 = p.UNLOADED_RADIUS;
  const double Fz0 = p.FNOMIN;
  const double pr = in.p_Pa > 0.0 ? in.p_Pa : p.INFLPRES;
  const double dpi = p.has_pressure_model() ? (pr - p.NOMPRES) / p.NOMPRES : 0.0;
  const double rho_fr = in.deflection_m;
  if (rho_fr <= 0.0) return MfVerticalOutput{};
  double fz = 0.0, k = 0.0;
  if (!p.deflection_table_m.empty()) {
    const auto& x = p.deflection_table_m;
    const auto& y = p.deflection_load_N;
    std::size_t i = 1;
    while (i + 1 < x.size() && x[i] < rho_fr) ++i;
    k = (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
    fz = y[i - 1] + k * (rho_fr - x[i - 1]);
  } else {
    const double pf = 1.0 + p.PFZ1 * dpi;
    const double fx_term = p.Q_FCX * in.Fx_N / Fz0;
    const double base =
        1.0 + p.Q_V2 * (R0 / p.LONGVL) * std::abs(in.omega_radps) - fx_term * fx_term;
    if (p.version == MfVersion::mf62) {
      stages::Mf62Lanes<1> c;
      c.Romega[0] = free_radius_m(in.omega_radps);
      c.g[0] = in.gamma_rad;
      c.Fy[0] = in.Fy_N;
      c.base[0] = base;
      c.pf[0] = pf;
      c.ct[0] = (1.075 - 0.5 * p.ASPECT_RATIO) * p.WIDTH / 8.0 * std::abs(std::tan(in.gamma_rad));
      stages::mf62_stiffness_law<1>(*this, c, &rho_fr, &fz, &k);
    } else {
      // MF 5.2/6.1 (A3.3).
      const double fy = p.Q_FCY * in.Fy_N / Fz0;
      const double fcorr = (base - fy * fy) * pf;
      const double x = rho_fr / R0;
      fz = fcorr * (qfz1_ * x + p.Q_FZ2 * x * x) * Fz0;
      k = fcorr * (qfz1_ + 2.0 * p.Q_FZ2 * x) * Fz0 / R0;
    }
  }
  return stages::finish_vertical(*this, rho_fr, free_radius_m(in.omega_radps),
                                 in.deflection_rate_mps, fz, k);
}

namespace stages {

// MF 6.2: solve Fz(rho_fr) = Fz by Newton's method on the exact tangent, kept inside a
// bracket that bisection falls back to; start from the 6.1 law without the camber and
// Fy terms. All lanes iterate together; each stops at its own convergence, so every
// lane follows the one-point sequence. Lanes with Fz <= 0 are skipped.
template <int W>
static void mf62_deflection(const MfModel& m, EvalState<W>& s) {
  const MfParams& p = m.params();
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN, V0 = p.LONGVL, qfz1 = m.q_fz1();
  Mf62Lanes<W> c;
  double x[W], lo[W], hi[W], tg[W], fz[W], k[W];
  bool done[W];
  lanes::tan<W>(s.gamma, tg);
  for (int i = 0; i < W; ++i) {
    const double omega = s.omega[i], Fx = s.Fx[i];
    const double fx_t = p.Q_FCX * Fx / Fz0;
    c.Romega[i] = m.free_radius_m(omega);
    c.g[i] = s.gamma[i];
    c.Fy[i] = s.Fy[i];
    c.base[i] = 1.0 + p.Q_V2 * (R0 / V0) * std::abs(omega) - fx_t * fx_t;
    c.pf[i] = 1.0 + p.PFZ1 * s.dpi[i];
    c.ct[i] = (1.075 - 0.5 * p.ASPECT_RATIO) * p.WIDTH / 8.0 * std::abs(tg[i]);
    const double c0 =
        s.Fz[i] / std::max((1.0 + p.Q_V2 * (R0 / V0) * std::abs(omega) - fx_t * fx_t) *
                               (1.0 + p.PFZ1 * s.dpi[i]) * Fz0,
                           1e-12);
    x[i] = R0 * (p.Q_FZ2 > 0.0
                     ? (-qfz1 + std::sqrt(qfz1 * qfz1 + 4.0 * p.Q_FZ2 * c0)) / (2.0 * p.Q_FZ2)
                     : c0 / qfz1);
    lo[i] = 0.0;
    hi[i] = std::numeric_limits<double>::infinity();
    done[i] = !(s.Fz[i] > 0.0);
  }
  for (int it = 0; it < 50; ++it) {
    bool all = true;
    for (int i = 0; i < W; ++i) all = all && done[i];
    if (all) break;
    bool active[W];
    for (int i = 0; i < W; ++i) active[i] = !done[i];
    mf62_stiffness_law<W>(m, c, x, fz, k, active);
    for (int i = 0; i < W; ++i) {
      if (done[i]) continue;
      // As vertical_force(): a non-positive deflection carries nothing.
      const MfVerticalOutput v =
          x[i] > 0.0 ? finish_vertical(m, x[i], c.Romega[i], 0.0, fz[i], k[i]) : MfVerticalOutput{};
      const double f = v.Fz_N - s.Fz[i];
      if (std::abs(f) <= 1e-9 * Fz0) {
        done[i] = true;
        continue;
      }
      (f < 0.0 ? lo[i] : hi[i]) = x[i];
      double xn = x[i] - f / std::max(v.stiffness_Npm, 1e-3 * s.Cz_p[i]);
      if (!(xn > lo[i] && xn < hi[i]))
        xn = std::isfinite(hi[i]) ? 0.5 * (lo[i] + hi[i]) : 2.0 * x[i];
      x[i] = xn;
    }
  }
  for (int i = 0; i < W; ++i) {
    if (!(s.Fz[i] > 0.0)) continue;
    s.Rl[i] = c.Romega[i] - x[i];
    s.rho[i] = x[i] + m.camber_deflection_m(s.Rl[i], c.Romega[i], s.gamma[i], x[i]);
  }
}

// Deflection and loaded radius of one loaded point (Fz > 0).
template <int W>
static void deflection_point(const MfModel& m, EvalState<W>& s, int i) {
  const MfParams& p = m.params();
  const double R0 = p.UNLOADED_RADIUS, Fz0 = p.FNOMIN, V0 = p.LONGVL;
  const double Fz = s.Fz[i], Fx = s.Fx[i], Fy = s.Fy[i], omega = s.omega[i];
  const double dpi = s.dpi[i], Romega = s.Romega[i], qfz1 = m.q_fz1();
  double rho = 0.0, Rl = Romega;
  if (!p.deflection_table_m.empty()) {
    // Invert the deflection-load table (piecewise linear, extended linearly).
    const auto& x = p.deflection_table_m;
    const auto& y = p.deflection_load_N;
    std::size_t k = 1;
    while (k + 1 < x.size() && y[k] < Fz) ++k;
    const double slope = (y[k] - y[k - 1]) / (x[k] - x[k - 1]);
    rho = x[k - 1] + (Fz - y[k - 1]) / slope;
  } else {
    // MF 5.2/6.1 (A3.3): Fz = fcorr (qFz1 rho/R0 + qFz2 (rho/R0)^2) (1 + pFz1 dpi) Fz0.
    const double fcorr =
        (1.0 + p.Q_V2 * (R0 / V0) * std::abs(omega) - (p.Q_FCX * Fx / Fz0) * (p.Q_FCX * Fx / Fz0) -
         (p.Q_FCY * Fy / Fz0) * (p.Q_FCY * Fy / Fz0)) *
        (1.0 + p.PFZ1 * dpi) * Fz0;
    const double c = Fz / std::max(fcorr, 1e-12);
    const double x = p.Q_FZ2 > 0.0
                         ? (-qfz1 + std::sqrt(qfz1 * qfz1 + 4.0 * p.Q_FZ2 * c)) / (2.0 * p.Q_FZ2)
                         : c / qfz1;
    rho = std::max(x * R0, 0.0);
  }
  if (p.version != MfVersion::mf62) Rl = Romega - rho;
  s.rho[i] = rho;
  s.Rl[i] = Rl;
}

template <int W>
void vertical_geometry(const MfModel& m, const EvalConfig& c, EvalState<W>& s) {
  const MfParams& p = m.params();
  const double R0 = p.UNLOADED_RADIUS;
  double n[W], cb[W];
  const bool mf62 = p.deflection_table_m.empty() && p.version == MfVersion::mf62;
  for (int i = 0; i < W; ++i) {
    s.rho[i] = 0.0;
    s.Rl[i] = s.Romega[i];
  }
  if (mf62) mf62_deflection(m, s);
  for (int i = 0; i < W; ++i) {
    if (s.Fz[i] > 0.0 && !mf62) deflection_point(m, s, i);
    s.Cz[i] = s.rho[i] > 0.0 ? s.Fz[i] / s.rho[i] : s.Cz_p[i];  // secant stiffness Fz / rho
    // Contact patch: beyond bottoming it no longer grows with load.
    const double Cz_p = s.Cz_p[i];
    double Fz_patch = s.Fz_in[i];
    const double Rl_lin = R0 - s.Fz_in[i] / Cz_p;
    if (p.RIM_RADIUS > 0.0 && Rl_lin < p.RIM_RADIUS + p.BOTTOM_OFFST) {
      Fz_patch = std::max(R0 - p.RIM_RADIUS - p.BOTTOM_OFFST, 0.0) * Cz_p;
    }
    n[i] = c.v52 ? Fz_patch / p.FNOMIN : Fz_patch / (Cz_p * R0);
  }
  if (c.v52) {
    for (int i = 0; i < W; ++i) {
      s.a[i] = R0 * (m.q_a2() * n[i] + m.q_a1() * std::sqrt(n[i]));
      s.b[i] = 0.5 * p.WIDTH;
    }
  } else {
    lanes::cbrt<W>(n, cb);
    for (int i = 0; i < W; ++i) {
      s.a[i] = R0 * (p.Q_RA2 * n[i] + p.Q_RA1 * std::sqrt(n[i]));
      s.b[i] = p.WIDTH * (p.Q_RB2 * n[i] + p.Q_RB1 * cb[i]);
    }
  }
}

template void vertical_geometry<1>(const MfModel&, const EvalConfig&, EvalState<1>&);
template void vertical_geometry<kBatchLanes>(const MfModel&, const EvalConfig&,
                                             EvalState<kBatchLanes>&);

}  // namespace stages
}  // namespace bt::mf

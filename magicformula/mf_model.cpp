// Steady-state Magic Formula. Equation numbers: (4.E..) Pacejka, Tire and Vehicle
// Dynamics, 3rd ed. 2012, section 4.3.2; (A..) Besselink, Schmeitz & Pacejka 2010,
// appendix ("TNO form"); (A3.x) the book's appendix 3. MF 5.2 (PAC2002) is evaluated as
// the special case the 6.1 equations reduce to when the 6.x coefficients are zero, with
// the 5.2-only terms (PHY3, LGAX/LGAY/LGAZ, PTX/PTY relaxation, 5.2 Mz and My) added
// where the 5.2 equations differ.
#include "magicformula/mf_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace bt::mf {
namespace {

constexpr double kEps = 1e-6;  // the epsilon of (4.E6a) etc.: keeps denominators non-zero
constexpr double kPi = std::numbers::pi;

inline double sgn(double x) {
  return x >= 0.0 ? 1.0 : -1.0;
}  // sgn(0) = +1
// cos(atan(x)), exactly, without the two transcendental calls.
inline double cos_atan(double x) {
  return 1.0 / std::sqrt(1.0 + x * x);
}
// The Magic Formula y = D sin[C atan{Bx - E(Bx - atan Bx)}] without D and shifts.
inline double mf_sin(double B, double C, double E, double x) {
  const double bx = B * x;
  return std::sin(C * std::atan(bx - E * (bx - std::atan(bx))));
}
inline double mf_cos(double B, double C, double E, double x) {
  const double bx = B * x;
  return std::cos(C * std::atan(bx - E * (bx - std::atan(bx))));
}
inline double plus_eps(double x) {
  return x + kEps * sgn(x);
}
// sin(n atan(z)); for the common n = 2 exactly 2z / (1 + z^2).
inline double sin_n_atan(double n, double z) {
  return n == 2.0 ? 2.0 * z / (1.0 + z * z) : std::sin(n * std::atan(z));
}

}  // namespace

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
  const double pr = p_Pa > 0.0 ? p_Pa : p_.INFLPRES;
  const double dpi = p_.has_pressure_model() ? (pr - p_.NOMPRES) / p_.NOMPRES : 0.0;
  const double Cz = p_.VERTICAL_STIFFNESS * (1.0 + p_.PFZ1 * dpi);
  const double Fz0 = p_.FNOMIN;
  const double fz = std::max(Fz_N, 0.0);
  // (A3.4)/(7): Re = Romega - Fz0/Cz (D atan(B Fz/Fz0) + F Fz/Fz0).
  return free_radius_m(omega_radps) -
         Fz0 / Cz * (p_.DREFF * std::atan(p_.BREFF * fz / Fz0) + p_.FREFF * fz / Fz0);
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

template <bool kGeometry>
MfOutput MfModel::evaluate_impl(const MfInput& in, const MfOptions& opt, MfDetail* detail) const {
  const MfParams& p = p_;
  const bool v52 = p.version == MfVersion::kMf52;
  const bool lim = opt.limits;
  // USE_MODE (mf_params.h): which slip forces; 5 turns the turn-slip factors on.
  const MfSlipForces use = p.use_mode.slip;
  const bool combined = use == MfSlipForces::kCombined || use == MfSlipForces::kCombinedTurnSlip;
  const bool ts = opt.turn_slip || use == MfSlipForces::kCombinedTurnSlip;

  // Mirroring: a tyre mounted on the other side than it was fitted on sees alpha,
  // gamma and turn slip reversed, and returns Fy, Mx, Mz reversed.
  bool mirror = false;
  if (opt.mount == MfOptions::Mount::kLeft) mirror = p.side == TyreSide::kRight;
  if (opt.mount == MfOptions::Mount::kRight) mirror = p.side == TyreSide::kLeft;
  if (p.use_mode.mirrored) mirror = !mirror;  // negative 5.x USE_MODE
  const double ms = mirror ? -1.0 : 1.0;

  // ---- inputs and limits ----------------------------------------------------------
  const double Fz_in = std::max(in.Fz_N, 0.0);
  const double Vx = in.Vx_mps;
  double kappa = in.kappa;
  double alpha = ms * in.alpha_rad;
  double gamma = ms * in.gamma_rad;
  double phit = ms * in.phit_1pm;
  double press = in.p_Pa > 0.0 ? in.p_Pa : p.INFLPRES;
  double Fz = Fz_in;
  double Fz_mz = Fz_in;  // load used in the Mz peak factors (FZMIN floor, MF-Tyre)
  double Fz_mx = Fz_in;  // load used in Mx (fades as (Fz/FZMIN)^2 below FZMIN, MF-Tyre)
  double Fz_my = Fz_in;  // load used in My (fades as Fz/FZMIN below FZMIN)
  double smooth = 1.0;   // low-speed reduction of the shifts, trail and Mzr
  if (lim) {
    const double vxlow = p.VXLOW;
    if (std::abs(Vx) < vxlow) {
      // Low-speed model: slip is scaled linearly toward standstill, the shifts (which
      // would give forces at zero slip) fade smoothly with a cosine ramp.
      const double r = std::abs(Vx) / vxlow;
      kappa *= r;
      phit *= r;
      smooth = 0.5 * (1.0 - std::cos(kPi * r));
    }
    // Side slip fades when the whole contact speed is below VXLOW.
    const double vsum = std::abs(Vx) + std::abs(std::tan(alpha) * Vx);
    if (vsum < vxlow) alpha *= vsum / vxlow;
    alpha = std::clamp(alpha, p.ALPMIN, p.ALPMAX);
    gamma = std::clamp(gamma, p.CAMMIN, p.CAMMAX);
    kappa = std::clamp(kappa, p.KPUMIN, p.KPUMAX);
    press = std::clamp(press, p.PRESMIN, p.PRESMAX);
    // Above FZMAX the load is clamped. Below FZMIN it is not raised (that would put
    // force on an unloaded tyre); MF-Tyre instead floors the Mz load at FZMIN and fades
    // Mx, My quadratically / linearly toward zero load.
    Fz = std::min(Fz_in, p.FZMAX);
    Fz_mz = Fz > 0.0 ? std::max(Fz, p.FZMIN) : 0.0;
    Fz_mx = Fz;
    Fz_my = Fz;
    if (std::isfinite(p.FZMIN) && p.FZMIN > 0.0 && Fz < p.FZMIN) {
      const double r = Fz / p.FZMIN;
      Fz_mx = Fz * r * r;
      Fz_my = Fz * r;
    }
  }
  // The turn-slip input is per unit forward distance (-psi_dot/Vx); the equations take
  // it per unit contact speed, -psi_dot/Vc = phit cos(alpha).
  if (phit != 0.0) phit *= std::cos(alpha);

  // ---- basic quantities -------------------------------------------------------------
  const double R0 = p.UNLOADED_RADIUS;
  const double V0 = p.LONGVL;
  const double Fz0 = p.FNOMIN;
  const double Fz0p = p.LFZO * Fz0;                                // (4.E1)
  const double dfz = (Fz - Fz0p) / Fz0p;                           // (4.E2a)
  const double dpi = v52 ? 0.0 : (press - p.NOMPRES) / p.NOMPRES;  // (4.E2b)
  const double absVx = std::abs(Vx);
  const double Vsx = -kappa * absVx;  // (4.E5)
  const double tan_alpha = std::tan(alpha);
  const double Vsy = tan_alpha * absVx;  // (4.E3)
  const double Vs = std::sqrt(Vsx * Vsx + Vsy * Vsy);
  const double Vc = std::sqrt(Vx * Vx + Vsy * Vsy);
  const double cos_alpha_p = Vx / (Vc + kEps);  // cos(alpha'), (4.E6)
  // Slip measures: TNO uses alpha and gamma directly; the book alpha* = tan(alpha)
  // sgn(Vcx), gamma* = sin(gamma) (4.E3, 4.E4).
  const double as = opt.book_slip ? tan_alpha * sgn(Vx) : alpha;
  const double gs = opt.book_slip ? std::sin(gamma) : gamma;
  // Friction scaling (4.E7); the digressive factor (4.E8) with A_mu = 1, the value
  // with which MF-Tyre evaluates lambda'_mu (TNO form; the book suggests 10).
  const double lmux_s = p.LMUX / (1.0 + p.LMUV * Vs / V0);
  const double lmuy_s = p.LMUY / (1.0 + p.LMUV * Vs / V0);
  const double lmux_p = lmux_s;
  const double lmuy_p = lmuy_s;
  // MF 5.2 camber scalings (gamma_x, gamma_y, gamma_z); 1 in 6.x files.
  // Book slip: gamma* = sin(gamma) enters only the equations the book writes with
  // gamma* (Fy0, Kya, the Mz shifts, Et, Dr, combined-slip weights). It does not enter
  // mu_x (4.E13 has gamma^2), nor the equations evaluated in their TNO form (Bt A58,
  // Dt A60, s A56, Mx, My), which the TNO manual writes with gamma itself. gx, gz: the
  // plain-gamma (TNO) forms; gy, gzs: the gamma* forms.
  const double gx = v52 ? gamma * p.LGAX : gamma;
  const double gy = v52 ? gs * p.LGAY : gs;
  const double gzs = v52 ? gs * p.LGAZ : gs;
  const double gz = v52 ? gamma * p.LGAZ : gamma;

  // ---- spin rate and effective rolling radius ---------------------------------------
  const double Cz_p = p.VERTICAL_STIFFNESS * (1.0 + p.PFZ1 * dpi);
  // (7), at the load the formulas use (above FZMAX the clamped one: the radius law is
  // not meant for arbitrary loads and would turn negative).
  const double re_load =
      Fz0 / Cz_p * (p.DREFF * std::atan(p.BREFF * Fz / Fz0) + p.FREFF * Fz / Fz0);
  double omega = in.omega_radps;
  double Romega = 0.0, Re = 0.0;
  if (omega != 0.0) {
    Romega = free_radius_m(omega);
    Re = Romega - re_load;
  } else {
    // Not given: free rolling, omega = (1 + kappa) Vx / Re. With Romega = R0 (Q_RE0 +
    // Q_V1 (omega R0/V0)^2) that is Re = A + B / Re^2, solved by Newton's method from
    // Re = A (B is the small centrifugal term: one or two steps).
    const double A = R0 * p.Q_RE0 - re_load;
    const double w = R0 * (1.0 + in.kappa) * Vx / V0;
    const double B = R0 * p.Q_V1 * w * w;
    Re = A;
    if (B != 0.0 && A > 0.0) {
      for (int i = 0; i < 20; ++i) {
        const double f = Re - A - B / (Re * Re);
        const double step = f / (1.0 + 2.0 * B / (Re * Re * Re));
        Re -= step;
        if (std::abs(step) <= 1e-15 * Re) break;
      }
    }
    omega = (1.0 + in.kappa) * Vx / Re;
    Romega = free_radius_m(omega);
  }

  // ---- turn slip (book section 4.3.3, eqs 4.75-4.106) ----------------------------
  double zeta[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  double phi = 0.0;
  const double eps_g = p.PECP1 * (1.0 + p.PECP2 * dfz);  // (4.90) camber reduction
  if (ts) {
    zeta[0] = 0.0;
    // Spin: phi = -(psi_dot - (1 - eps_gamma) Omega sin gamma) / Vc  (4.76), with the
    // contact speed kept above VXLOW so standstill does not divide by zero.
    const double Vcp = std::max(Vc, p.VXLOW);
    phi = phit + (1.0 - eps_g) * omega * std::sin(gamma) / Vcp;
    const double Bxp = p.PDXP1 * (1.0 + p.PDXP2 * dfz) * cos_atan(p.PDXP3 * kappa);      // (4.106)
    zeta[1] = cos_atan(Bxp * R0 * phi);                                                  // (4.105)
    const double Byp = p.PDYP1 * (1.0 + p.PDYP2 * dfz) * cos_atan(p.PDYP3 * tan_alpha);  // (4.78)
    const double r0phi = R0 * std::abs(phi);
    zeta[2] = cos_atan(Byp * (r0phi + p.PDYP4 * std::sqrt(r0phi)));  // (4.77)
    zeta[3] = cos_atan(p.PKYP1 * R0 * R0 * phi * phi);               // (4.79)
    zeta[5] = cos_atan(p.QDTP1 * R0 * phi);                          // (4.91)
    zeta[6] = cos_atan(p.QBRP1 * R0 * phi);                          // (4.102)
  }

  // ---- pure longitudinal force Fx0 (4.E9-4.E18) -------------------------------------
  const double Cx = p.PCX1 * p.LCX;
  double mux = (p.PDX1 + p.PDX2 * dfz) * (1.0 + p.PPX3 * dpi + p.PPX4 * dpi * dpi) *
               (1.0 - p.PDX3 * gx * gx) * lmux_s;
  if (Fz == 0.0) mux = 0.0;
  const double Dx = mux * Fz * zeta[1];
  const double Kxk = Fz * (p.PKX1 + p.PKX2 * dfz) * std::exp(p.PKX3 * dfz) *
                     (1.0 + p.PPX1 * dpi + p.PPX2 * dpi * dpi) * p.LKX;
  const double Bx = Kxk / plus_eps(Cx * Dx);
  const double SHx = (p.PHX1 + p.PHX2 * dfz) * p.LHX * smooth;
  const double SVx = Fz * (p.PVX1 + p.PVX2 * dfz) * p.LVX * lmux_p * zeta[1] * smooth;
  const double kx = kappa + SHx;
  double Ex = (p.PEX1 + p.PEX2 * dfz + p.PEX3 * dfz * dfz) * (1.0 - p.PEX4 * sgn(kx)) * p.LEX;
  if (lim) Ex = std::min(Ex, 1.0);
  const double Fx0 = Dx * mf_sin(Bx, Cx, Ex, kx) + SVx;

  // ---- pure lateral force Fy0 (4.E19-4.E30) -----------------------------------------
  const double Cy = p.PCY1 * p.LCY;
  // Cornering stiffness at gamma = 0 (also used by Mz' and turn slip), then (4.E25);
  // the latter reuses the former when gamma does not enter the sine (PKY5 = 0).
  const double kya_lin = p.PKY1 * Fz0p * (1.0 + p.PPY1 * dpi) * zeta[3] * p.LKY;
  const double Kya0 = kya_lin * sin_n_atan(p.PKY4, Fz / Fz0p / (p.PKY2 * (1.0 + p.PPY2 * dpi)));
  const double Kya =
      (p.PKY5 == 0.0 || gy == 0.0
           ? Kya0
           : kya_lin *
                 sin_n_atan(p.PKY4,
                            Fz / Fz0p / ((p.PKY2 + p.PKY5 * gy * gy) * (1.0 + p.PPY2 * dpi)))) *
      (1.0 - p.PKY3 * std::abs(gy));
  const double Kyap = plus_eps(Kya);  // (4.E39)
  const double SVyg =
      Fz * (p.PVY3 + p.PVY4 * dfz) * gy * (v52 ? 1.0 : p.LKYC) * lmuy_p * zeta[2];  // (4.E28)
  double Kyg0 = 0.0;  // camber stiffness (4.E30)
  if (v52) {
    Kyg0 = (p.PHY3 * Kya0 + Fz * (p.PVY3 + p.PVY4 * dfz)) * p.LGAY;
  } else {
    Kyg0 = Fz * (p.PKY6 + p.PKY7 * dfz) * (1.0 + p.PPY5 * dpi) * p.LKYC;
  }
  if (ts) {
    // Turn-slip side-force shift SHyphi (4.E80-4.E88) and zeta4 (4.E84).
    const double KyRp0 = Kyg0 / (1.0 - eps_g);                                // (4.89)
    const double CHyp = p.PHYP1;                                              // (4.E85)
    const double DHyp = (p.PHYP2 + p.PHYP3 * dfz) * sgn(Vx);                  // (4.E86)
    const double EHyp = lim ? std::min(p.PHYP4, 1.0) : p.PHYP4;               // (4.E87)
    const double BHyp = KyRp0 / plus_eps(CHyp * DHyp * plus_eps(Kya0));       // (4.E88)
    const double SHyp = DHyp * mf_sin(BHyp, CHyp, EHyp, R0 * phi) * sgn(Vx);  // (4.E80)
    zeta[4] = 1.0 + SHyp - SVyg / Kyap;
  }
  double SHy = 0.0;
  if (v52) {
    SHy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + p.PHY3 * gy;  // MF 5.2
  } else {
    SHy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + (Kyg0 * gy - SVyg) / Kyap * zeta[0] + zeta[4] -
          1.0;  // (4.E27)
  }
  SHy *= smooth;
  const double SVy0 = Fz * (p.PVY1 + p.PVY2 * dfz) * p.LVY * lmuy_p;  // gamma-free part
  const double SVy = (SVy0 * zeta[2] + SVyg) * smooth;                // (4.E29)
  const double ay = as + SHy;                                         // (4.E20)
  double muy = (p.PDY1 + p.PDY2 * dfz) * (1.0 + p.PPY3 * dpi + p.PPY4 * dpi * dpi) *
               (1.0 - p.PDY3 * gy * gy) * lmuy_s;  // (4.E23)
  if (Fz == 0.0) muy = 0.0;
  const double Dy = muy * Fz * zeta[2];  // (4.E22)
  double Ey = (p.PEY1 + p.PEY2 * dfz) *
              (1.0 + p.PEY5 * gy * gy - (p.PEY3 + p.PEY4 * gy) * sgn(ay)) * p.LEY;  // (4.E24)
  if (lim) Ey = std::min(Ey, 1.0);
  const double By = Kya / plus_eps(Cy * Dy);  // (4.E26)
  const double Fy0 = Dy * mf_sin(By, Cy, Ey, ay) + SVy;

  // ---- combined slip Fx (4.E50-4.E57) -----------------------------------------------
  const double Cxa = p.RCX1;
  double Exa = p.REX1 + p.REX2 * dfz;
  if (lim) Exa = std::min(Exa, 1.0);
  const double SHxa = p.RHX1;
  const double Bxa = (p.RBX1 + p.RBX3 * gs * gs) * cos_atan(p.RBX2 * kappa) * p.LXAL;
  double Gxa = combined ? mf_cos(Bxa, Cxa, Exa, as + SHxa) / mf_cos(Bxa, Cxa, Exa, SHxa) : 1.0;

  // ---- combined slip Fy (4.E58-4.E67) -----------------------------------------------
  const double DVyk =
      muy * Fz * (p.RVY1 + p.RVY2 * dfz + p.RVY3 * gs) * cos_atan(p.RVY4 * as) * zeta[2];
  double SVyk =
      combined ? DVyk * std::sin(p.RVY5 * std::atan(p.RVY6 * kappa)) * p.LVYKA * smooth : 0.0;
  const double SHyk = p.RHY1 + p.RHY2 * dfz;
  double Eyk = p.REY1 + p.REY2 * dfz;
  if (lim) Eyk = std::min(Eyk, 1.0);
  const double Cyk = p.RCY1;
  const double Byk = (p.RBY1 + p.RBY4 * gs * gs) * cos_atan(p.RBY2 * (as - p.RBY3)) * p.LYKA;
  double Gyk = combined ? mf_cos(Byk, Cyk, Eyk, kappa + SHyk) / mf_cos(Byk, Cyk, Eyk, SHyk) : 1.0;
  if (combined && p.friction_ellipse) {
    // FE_METHOD = 'YES' (PAC2002): the weighting functions are replaced by the friction
    // ellipse. With the slips shifted to where the pure-slip forces vanish, kc = kappa +
    // SHx + SVx/Kxk and sa = sin(alpha + SHy + SVy/Kya), and the friction used by the
    // pure-slip forces, mx = |Fx0 - SVx|/Fz and my = |Fy0 - SVy|/Fz, of the peaks Dx/Fz and
    // Dy/Fz, the combined forces lie on the ellipse through both peaks in the direction
    // of the slip vector: Gx = |kc| / hypot(kc, mx sa Fz/Dy), Gy = |sa| / hypot(my kc Fz/Dx,
    // sa). (Algebraically the Adams/Chrono form mu_c = 1/hypot(1/mu_act, tan(beta)/mu_max),
    // tan(beta) = |sa|/|kc|, written to stay finite at zero slip.)
    const double kc = kappa + SHx + SVx / plus_eps(Kxk);
    const double sa = std::sin(as + SHy + SVy / Kyap);
    const double mx = Fz > 0.0 ? std::abs(Fx0 - SVx) / Fz : 0.0;
    const double my = Fz > 0.0 ? std::abs(Fy0 - SVy) / Fz : 0.0;
    const double mxmax = Fz > 0.0 ? std::abs(Dx) / Fz : 0.0;
    const double mymax = Fz > 0.0 ? std::abs(Dy) / Fz : 0.0;
    const double hx = std::hypot(kc, mymax > 0.0 ? mx * sa / mymax : 0.0);
    const double hy = std::hypot(mxmax > 0.0 ? my * kc / mxmax : 0.0, sa);
    Gxa = hx > 0.0 ? std::abs(kc) / hx : 1.0;
    Gyk = hy > 0.0 ? std::abs(sa) / hy : 1.0;
    SVyk = 0.0;
  }
  const double Fx = Gxa * Fx0;
  const double Fy = Gyk * Fy0 + SVyk;

  // ---- aligning moment (4.E31-4.E49, combined 4.E71-4.E78; TNO form A54-A60) ---------
  const double SHf = SHy + SVy / Kyap;                                       // (4.E38)
  const double ar = as + SHf;                                                // (4.E37)
  const double SHt = p.QHZ1 + p.QHZ2 * dfz + (p.QHZ3 + p.QHZ4 * dfz) * gzs;  // (4.E35)
  const double at = as + SHt;                                                // (4.E34)
  // TNO form (A58): (1 + QBZ4 gamma + QBZ5 |gamma|); the book (4.E40) has QBZ5|g|+QBZ6 g^2.
  const double Bt = (p.QBZ1 + p.QBZ2 * dfz + p.QBZ3 * dfz * dfz) *
                    (1.0 + p.QBZ4 * gz + p.QBZ5 * std::abs(gz)) * p.LKY / lmuy_s;
  const double Ct = p.QCZ1;  // (4.E41)
  // TNO form (A60): QDZ3 gamma (the book has QDZ3 |gamma*|).
  const double Dt = (p.QDZ1 + p.QDZ2 * dfz) * (1.0 - p.PPZ1 * dpi) *
                    (1.0 + p.QDZ3 * gz + p.QDZ4 * gz * gz) * Fz_mz * (R0 / Fz0p) * p.LTR * zeta[5];
  double Et = (p.QEZ1 + p.QEZ2 * dfz + p.QEZ3 * dfz * dfz) *
              (1.0 + (p.QEZ4 + p.QEZ5 * gzs) * (2.0 / kPi) * std::atan(Bt * Ct * at));  // (4.E44)
  if (lim) Et = std::min(Et, 1.0);
  const double Br = (p.QBZ9 * p.LKY / lmuy_s + p.QBZ10 * By * Cy) * zeta[6];  // (4.E45)
  if (ts) {
    // Turning moment at large spin: zeta7, zeta8 (book eqs 4.93-4.103).
    const double Mzp_inf =
        std::max(p.QCRP1 * std::abs(muy) * R0 * Fz * std::sqrt(Fz / Fz0p) * p.LMP, 1e-6);
    const double CDrp = p.QDRP1;
    const double DDrp = Mzp_inf / std::sin(0.5 * kPi * CDrp);
    const double Kzgr0 = Fz * R0 * (p.QDZ8 + p.QDZ9 * dfz) * p.LKZC;
    const double BDrp = Kzgr0 / plus_eps(CDrp * DDrp * (1.0 - eps_g));
    const double Drp = DDrp * std::sin(CDrp * std::atan(BDrp * R0 * phi));
    const double Mzp90 = Mzp_inf * (2.0 / kPi) * std::atan(p.QCRP2 * R0 * std::abs(phit)) * Gyk;
    zeta[7] =
        (2.0 / kPi) * std::acos(std::clamp(Mzp90 / std::max(std::abs(Drp), 1e-12), -1.0, 1.0));
    zeta[8] = 1.0 + Drp;
  }
  const double Cr = zeta[7];
  // cos(alpha*); for alpha* = alpha (|alpha| < pi/2) it follows from tan(alpha) exactly.
  const double cos_as = opt.book_slip || std::abs(as) >= 1.5 ? std::cos(as) : cos_atan(tan_alpha);
  const double Dr = Fz_mz * R0 *
                        ((p.QDZ6 + p.QDZ7 * dfz) * p.LRES * zeta[2] +
                         ((p.QDZ8 + p.QDZ9 * dfz) * (1.0 + p.PPZ2 * dpi) +
                          (p.QDZ10 + p.QDZ11 * dfz) * std::abs(gzs)) *
                             gzs * p.LKZC * zeta[0]) *
                        lmuy_s * sgn(Vx) * cos_as +
                    zeta[8] - 1.0;  // (4.E47)
  // Combined-slip equivalent angles, TNO form (A54, A55): atan(sqrt(tan^2 a + ...)).
  const double kk = combined ? Kxk / Kyap * kappa : 0.0;  // uncombined: pure-slip Mz
  const double tar = std::tan(ar), tat = std::tan(at);
  const double ar_eq = std::atan(std::sqrt(tar * tar + kk * kk)) * sgn(ar);
  const double at_eq = std::atan(std::sqrt(tat * tat + kk * kk)) * sgn(at);
  // Moment arm of Fx, TNO form (A56): divided by Fz0, not Fz0'.
  const double s =
      !combined ? 0.0 : R0 * (p.SSZ1 + p.SSZ2 * (Fy / Fz0) + (p.SSZ3 + p.SSZ4 * dfz) * gz) * p.LS;
  // Residual moment (4.E75) as MF-Tyre evaluates it: without the cos(alpha') factor.
  const double Mzr =
      Dr * (Cr == 1.0 ? cos_atan(Br * ar_eq) : std::cos(Cr * std::atan(Br * ar_eq))) * smooth;
  const double t = Dt * mf_cos(Bt, Ct, Et, at_eq) * cos_alpha_p * smooth;  // (4.E73)
  double Mz = 0.0;
  if (v52) {
    // MF 5.2: Mz = -t (Fy - SVyk) + Mzr + s Fx.
    Mz = -t * (Fy - SVyk) + Mzr + s * Fx;
  } else {
    // MF 6.x: Mz' = -t Fy', Fy' = Gyk Fy0' (4.E74) with Fy0' the pure side force at
    // gamma = 0 and no turn slip (as MF-Tyre, without the low-speed fading, which the
    // trail carries). Re-evaluated only where gamma, turn slip or that fading change it.
    double Fy0p = Fy0;
    if (gy != 0.0 || ts || smooth != 1.0) {
      const double SHy0 = (p.PHY1 + p.PHY2 * dfz) * p.LHY;
      const double ay0 = as + SHy0;
      double muy0 = (p.PDY1 + p.PDY2 * dfz) * (1.0 + p.PPY3 * dpi + p.PPY4 * dpi * dpi) * lmuy_s;
      if (Fz == 0.0) muy0 = 0.0;
      const double Dy0 = muy0 * Fz;
      double Ey0 = (p.PEY1 + p.PEY2 * dfz) * (1.0 - p.PEY3 * sgn(ay0)) * p.LEY;
      if (lim) Ey0 = std::min(Ey0, 1.0);
      const double Kya00 = ts ? Kya0 / zeta[3] : Kya0;
      const double By0 = Kya00 / plus_eps(Cy * Dy0);
      Fy0p = Dy0 * mf_sin(By0, Cy, Ey0, ay0) + SVy0;
    }
    const double Fyp = Gyk * Fy0p;
    Mz = -t * Fyp + Mzr + s * Fx;  // (4.E71), (4.E72)
  }

  // ---- overturning moment, TNO form (A47 / equation manual) ------------------------
  const double fzr = Fz_mx / Fz0;
  const double Mx =
      R0 * Fz_mx * p.LMX *
          (p.QSX1 * p.LVMX - p.QSX2 * gamma * (1.0 + p.PPMX1 * dpi) + p.QSX3 * Fy / Fz0 +
           (p.QSX4 == 0.0 ? 0.0
                          : p.QSX4 * std::cos(p.QSX5 * std::atan((p.QSX6 * fzr) * (p.QSX6 * fzr))) *
                                std::sin(p.QSX7 * gamma + p.QSX8 * std::atan(p.QSX9 * Fy / Fz0))) +
           (p.QSX10 == 0.0 ? 0.0 : p.QSX10 * std::atan(p.QSX11 * fzr) * gamma)) +
      R0 * p.LMX *
          (Fy * (p.QSX13 + p.QSX14 * std::abs(gamma)) - Fz_mx * p.QSX12 * gamma * std::abs(gamma));

  // ---- rolling resistance moment, TNO form (A48); MF 5.2 form for 5.2 files --------
  const double vr = Vx / V0;
  const double fzy = Fz_my / Fz0;
  double My = 0.0;
  if (v52) {
    My = -R0 * Fz_my * p.LMY *
         (p.QSY1 + p.QSY2 * Fx / Fz0 + p.QSY3 * std::abs(vr) + p.QSY4 * vr * vr * vr * vr);
  } else {
    My = -R0 * Fz0 * p.LMY *
         (p.QSY1 + p.QSY2 * Fx / Fz0 + p.QSY3 * std::abs(vr) + p.QSY4 * vr * vr * vr * vr +
          (p.QSY5 + p.QSY6 * fzy) * gamma * gamma) *
         (Fz_my > 0.0
              ? std::pow(fzy, p.QSY7) * (p.QSY8 == 0.0 ? 1.0 : std::pow(press / p.NOMPRES, p.QSY8))
              : 0.0);
  }
  // Rolling resistance opposes the rotation: its sign follows the rolling speed
  // omega*Re, with a smooth (sine) change of sign within +-VXLOW of it.
  {
    const double vroll = omega * Re;
    if (std::abs(vroll) < p.VXLOW) {
      My *= std::sin(0.5 * kPi * vroll / p.VXLOW);
    } else if (vroll < 0.0) {
      My = -My;
    }
  }

  // ---- vertical: deflection, loaded radius, vertical stiffness ----------------------
  double rho = 0.0, Rl = Romega, Cz = 0.0, a = 0.0, b = 0.0;
  if constexpr (kGeometry) {
    if (Fz > 0.0) {
      if (!p.deflection_table_m.empty()) {
        // Invert the deflection-load table (piecewise linear, extended linearly).
        const auto& x = p.deflection_table_m;
        const auto& y = p.deflection_load_N;
        std::size_t i = 1;
        while (i + 1 < x.size() && y[i] < Fz) ++i;
        const double slope = (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
        rho = x[i - 1] + (Fz - y[i - 1]) / slope;
      } else if (p.version == MfVersion::kMf62) {
        MfVerticalInput vi;
        vi.Fx_N = Fx;
        vi.Fy_N = Fy;
        vi.gamma_rad = gamma;
        vi.omega_radps = omega;
        vi.p_Pa = press;
        // Solve Fz(rho_fr) = Fz by Newton's method on the exact tangent, kept inside a
        // bracket that bisection falls back to; start from the 6.1 law without the
        // camber and Fy terms.
        double lo = 0.0, hi = std::numeric_limits<double>::infinity();
        const double fx_t = p.Q_FCX * Fx / Fz0;
        const double c0 = Fz / std::max((1.0 + p.Q_V2 * (R0 / V0) * std::abs(omega) - fx_t * fx_t) *
                                            (1.0 + p.PFZ1 * dpi) * Fz0,
                                        1e-12);
        double x = R0 * (p.Q_FZ2 > 0.0 ? (-qfz1_ + std::sqrt(qfz1_ * qfz1_ + 4.0 * p.Q_FZ2 * c0)) /
                                             (2.0 * p.Q_FZ2)
                                       : c0 / qfz1_);
        for (int k = 0; k < 50; ++k) {
          vi.deflection_m = x;
          const MfVerticalOutput v = vertical_force(vi);
          const double f = v.Fz_N - Fz;
          if (std::abs(f) <= 1e-9 * Fz0) break;
          (f < 0.0 ? lo : hi) = x;
          double xn = x - f / std::max(v.stiffness_Npm, 1e-3 * Cz_p);
          if (!(xn > lo && xn < hi)) xn = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * x;
          x = xn;
        }
        Rl = Romega - x;
        rho = x + camber_deflection_m(Rl, Romega, gamma, x);
      } else {
        // MF 5.2/6.1 (A3.3): Fz = fcorr (qFz1 rho/R0 + qFz2 (rho/R0)^2) (1 + pFz1 dpi) Fz0.
        const double fcorr = (1.0 + p.Q_V2 * (R0 / V0) * std::abs(omega) -
                              (p.Q_FCX * Fx / Fz0) * (p.Q_FCX * Fx / Fz0) -
                              (p.Q_FCY * Fy / Fz0) * (p.Q_FCY * Fy / Fz0)) *
                             (1.0 + p.PFZ1 * dpi) * Fz0;
        const double c = Fz / std::max(fcorr, 1e-12);
        const double x = p.Q_FZ2 > 0.0 ? (-qfz1_ + std::sqrt(qfz1_ * qfz1_ + 4.0 * p.Q_FZ2 * c)) /
                                             (2.0 * p.Q_FZ2)
                                       : c / qfz1_;
        rho = std::max(x * R0, 0.0);
      }
      if (p.version != MfVersion::kMf62) Rl = Romega - rho;
    }
    Cz = rho > 0.0 ? Fz / rho : Cz_p;  // secant stiffness Fz / rho

    // ---- contact patch (A3.5-A3.6; 6.x eqs 9-10) -------------------------------------
    double Fz_patch = Fz_in;
    {
      // Beyond bottoming the patch no longer grows with load.
      const double Rl_lin = R0 - Fz_in / Cz_p;
      if (p.RIM_RADIUS > 0.0 && Rl_lin < p.RIM_RADIUS + p.BOTTOM_OFFST) {
        Fz_patch = std::max(R0 - p.RIM_RADIUS - p.BOTTOM_OFFST, 0.0) * Cz_p;
      }
    }
    if (v52) {
      const double fr = Fz_patch / Fz0;
      a = R0 * (qa2_ * fr + qa1_ * std::sqrt(fr));
      b = 0.5 * p.WIDTH;
    } else {
      const double n = Fz_patch / (Cz_p * R0);
      a = R0 * (p.Q_RA2 * n + p.Q_RA1 * std::sqrt(n));
      b = p.WIDTH * (p.Q_RB2 * n + p.Q_RB1 * std::cbrt(n));
    }
  }

  // ---- carcass stiffness and relaxation lengths (Besselink 2010 eqs 17-19) ----------
  double Cxs = p.LONGITUDINAL_STIFFNESS * (1.0 + p.PCFX1 * dfz + p.PCFX2 * dfz * dfz) *
               (1.0 + p.PCFX3 * dpi);
  double Cys =
      p.LATERAL_STIFFNESS * (1.0 + p.PCFY1 * dfz + p.PCFY2 * dfz * dfz) * (1.0 + p.PCFY3 * dpi);
  double sigx = 0.0, sigy = 0.0;
  if (v52) {
    // MF 5.2 relaxation lengths (PTX, PTY); carcass stiffness implied by sigma = K / C
    // when the file does not give it.
    sigx = (p.PTX1 + p.PTX2 * dfz) * std::exp(-p.PTX3 * dfz) * p.LSGKP * R0 * Fz / Fz0;
    sigy = (p.PTY2 != 0.0 ? p.PTY1 * std::sin(2.0 * std::atan(Fz / (p.PTY2 * Fz0p))) : 0.0) *
           (1.0 - p.PKY3 * std::abs(gamma * p.LGAY)) * R0 * p.LFZO * p.LSGAL;
    if (Cxs == 0.0 && sigx > 0.0) Cxs = std::abs(Kxk / sigx);
    if (Cys == 0.0 && sigy > 0.0) Cys = std::abs(Kya / sigy);
  } else {
    sigx = Cxs > 0.0 ? std::abs(Kxk / Cxs) : 0.0;
    sigy = Cys > 0.0 ? std::abs(Kya / Cys) : 0.0;
  }

  // USE_MODE 0/1/2: only the channels the mode names are evaluated, the others are 0.
  const bool lon = use != MfSlipForces::kNone && use != MfSlipForces::kLateral;
  const bool lat = use != MfSlipForces::kNone && use != MfSlipForces::kLongitudinal;
  MfOutput o;
  o.Fx_N = lon ? Fx : 0.0;
  o.Fy_N = lat ? ms * Fy : 0.0;
  o.Mx_Nm = lat ? ms * Mx : 0.0;
  o.My_Nm = lon ? My : 0.0;
  o.Mz_Nm = lat ? ms * Mz : 0.0;
  o.Re_m = Re;
  o.rho_m = rho;
  o.Rl_m = Rl;
  o.a_m = a;
  o.b_m = b;
  o.t_m = t;
  o.Mzr_Nm = ms * Mzr;
  o.mux = mux;
  o.muy = muy;
  o.Kxk_N = Kxk;
  o.Kya_Nprad = Kya;
  o.Cx_Npm = Cxs;
  o.Cy_Npm = Cys;
  o.Cz_Npm = Cz;
  o.sigmax_m = sigx;
  o.sigmay_m = sigy;
  o.omega_used_radps = omega;
  o.Fz_used_N = Fz;
  o.kappa_used = kappa;
  o.alpha_used_rad = ms * alpha;
  o.gamma_used_rad = ms * gamma;
  o.p_used_Pa = press;
  if (detail) {
    MfDetail& d = *detail;
    d.Fx0_N = Fx0;
    d.Fy0_N = ms * Fy0;
    d.Gxa = Gxa;
    d.Gyk = Gyk;
    d.SVyk_N = ms * SVyk;
    d.Bx = Bx;
    d.Cx = Cx;
    d.Dx_N = Dx;
    d.Ex = Ex;
    d.SHx = SHx;
    d.SVx_N = SVx;
    d.By = By;
    d.Cy = Cy;
    d.Dy_N = Dy;
    d.Ey = Ey;
    d.SHy = SHy;
    d.SVy_N = SVy;
    d.Kyg0_N = Kyg0;
    d.Mzr_pure_Nm = ms * Dr * std::cos(Cr * std::atan(Br * ar)) * cos_alpha_p * smooth;
    d.phi_1pm = phi;
    for (int i = 0; i < 9; ++i) d.zeta[i] = zeta[i];
    d.low_speed_factor = smooth;
  }
  return o;
}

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

MfVerticalOutput MfModel::vertical_force(const MfVerticalInput& in) const {
  const MfParams& p = p_;
  const double R0 = p.UNLOADED_RADIUS;
  const double Fz0 = p.FNOMIN;
  const double pr = in.p_Pa > 0.0 ? in.p_Pa : p.INFLPRES;
  const double dpi = p.has_pressure_model() ? (pr - p.NOMPRES) / p.NOMPRES : 0.0;
  const double rho_fr = in.deflection_m;
  MfVerticalOutput out;
  if (rho_fr <= 0.0) return out;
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
    if (p.version == MfVersion::kMf62) {
      // MF 6.2: the cambered tyre deflects more (rho_z = rho_fr + rho_zg) and the Fy
      // coupling depends on the deflection and on the camber side force Sfyg. The
      // tangent includes every term, so Newton on it converges quadratically.
      const double Romega = free_radius_m(in.omega_radps);
      const double g = in.gamma_rad;
      const double Rl = Romega - rho_fr;
      const double rr = Rl / Romega;
      const double Sfyg = (p.Q_FYS1 + p.Q_FYS2 * rr + p.Q_FYS3 * rr * rr) * g;
      const double dSfyg = -(p.Q_FYS2 + 2.0 * p.Q_FYS3 * rr) / Romega * g;
      double rho = rho_fr, drho = 1.0;
      const double den = p.Q_CAM1 * Romega + p.Q_CAM2 * Romega * Romega;
      if (g != 0.0 && den != 0.0) {
        const double ratio = (p.Q_CAM1 * Rl + p.Q_CAM2 * Rl * Rl) / den;
        const double dratio = -(p.Q_CAM1 + 2.0 * p.Q_CAM2 * Rl) / den;
        const double ct = (1.075 - 0.5 * p.ASPECT_RATIO) * p.WIDTH / 8.0 * std::abs(std::tan(g));
        rho += ratio * ratio * ct - p.Q_CAM3 * rho_fr * std::abs(g);
        drho += 2.0 * ratio * dratio * ct - p.Q_CAM3 * std::abs(g);
      }
      rho = std::max(rho, 1e-12);
      const double x = rho / R0;
      const double pw = p.Q_FCY2 == 0.0 ? 1.0 : std::pow(x, p.Q_FCY2);
      const double dpw = p.Q_FCY2 * pw / rho * drho;
      const double fy = pw * p.Q_FCY * (in.Fy_N - Sfyg) / Fz0;
      const double dfy = (dpw * (in.Fy_N - Sfyg) - pw * dSfyg) * p.Q_FCY / Fz0;
      const double fcorr = (base - fy * fy) * pf;
      const double dfcorr = -2.0 * fy * dfy * pf;
      const double gl = qfz1_ * x + p.Q_FZ2 * x * x;
      const double dgl = (qfz1_ + 2.0 * p.Q_FZ2 * x) / R0 * drho;
      fz = fcorr * gl * Fz0;
      k = (dfcorr * gl + fcorr * dgl) * Fz0;
    } else {
      // MF 5.2/6.1 (A3.3).
      const double fy = p.Q_FCY * in.Fy_N / Fz0;
      const double fcorr = (base - fy * fy) * pf;
      const double x = rho_fr / R0;
      fz = fcorr * (qfz1_ * x + p.Q_FZ2 * x * x) * Fz0;
      k = fcorr * (qfz1_ + 2.0 * p.Q_FZ2 * x) * Fz0 / R0;
    }
  }
  // Bottoming: the rim meets the road through the compressed tyre.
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
    const double Rl = free_radius_m(in.omega_radps) - rho_fr;
    const double pen = p.RIM_RADIUS + p.BOTTOM_OFFST - Rl;
    if (pen > 0.0) {
      fz += p.BOTTOM_STIFF * pen;
      k += p.BOTTOM_STIFF;
    }
  }
  fz += p.VERTICAL_DAMPING * in.deflection_rate_mps;
  out.Fz_N = std::max(fz, 0.0);
  out.stiffness_Npm = k;
  return out;
}

}  // namespace bt::mf

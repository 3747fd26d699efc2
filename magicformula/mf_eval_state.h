// The steady-state evaluation as named stages over one state struct (internal to
// magicformula/). Each stage reads what the earlier ones wrote and adds its own
// quantities; MfModel::evaluate runs them in order:
//   inputs_and_limits -> spin_and_rolling_radius -> turn_slip -> pure_fx0 -> pure_fy0
//   -> combined_slip -> aligning_moment -> overturning_and_rolling_moments
//   -> vertical_geometry (mf_vertical.cpp) -> carcass_and_relaxation.
// The state holds W operating points side by side ("lanes"): W = 1 is the one-point
// evaluation, W = kBatchLanes the batch path (MfModel::evaluate_batch), which evaluates
// the same expressions with vector elementary functions (mf_lane_math.h).
#pragma once

#include <cmath>

#include "magicformula/mf_model.h"

namespace bt::mf::stages {

constexpr int kBatchLanes = 8;

// What is the same for every point of one call: the file, the options, USE_MODE.
struct EvalConfig {
  bool v52 = false;        // MF 5.2 / PAC2002 equations
  bool limits = true;      // MfOptions::limits
  bool combined = true;    // USE_MODE asks for combined slip
  bool turn_slip = false;  // zeta factors evaluated
  bool book_slip = false;  // MfOptions::book_slip
  double ms = 1.0;         // -1: the tyre is evaluated mirrored
  double Fz0p = 0.0;       // (N) scaled nominal load LFZO FNOMIN (4.E1)
};
EvalConfig make_config(const MfParams& p, const MfOptions& opt);

template <int W>
struct EvalState {
  // Limits and inputs (the inputs after the low-speed model and the [*_RANGE] clamps).
  double kappa_in[W], omega_in[W];  // as given (the free-rolling spin uses kappa_in)
  double Fz_in[W], Vx[W], kappa[W], alpha[W], gamma[W], phit[W], press[W];
  double Fz[W], Fz_mz[W], Fz_mx[W], Fz_my[W];  // loads of the forces, Mz, Mx, My
  double smooth[W];                            // low-speed reduction (1 above VXLOW)
  // Basic quantities (4.E1-4.E8) and the camber measures.
  double dfz[W], dpi[W], tan_alpha[W], Vc[W], cos_alpha_p[W], as[W], gs[W];
  double lmux_s[W], lmuy_s[W], gx[W], gy[W], gzs[W], gz[W], Cz_p[W];
  // Spin and effective rolling radius.
  double omega[W], Romega[W], Re[W];
  // Turn slip.
  double zeta[9][W], phi[W], eps_g[W];
  // Pure longitudinal force.
  double mux[W], Dx[W], Kxk[W], Bx[W], SHx[W], SVx[W], Ex[W], Fx0[W];
  // Pure lateral force.
  double Kya0[W], Kya[W], Kyap[W], SVyg[W], Kyg0[W], SHy[W], SVy0[W], SVy[W];
  double muy[W], Dy[W], Ey[W], By[W], Fy0[W];
  // Combined slip.
  double Gxa[W], Gyk[W], SVyk[W], Fx[W], Fy[W];
  // Aligning moment.
  double ar[W], Br[W], Cr[W], Dr[W], t[W], Mzr[W], Mz[W];
  // Overturning and rolling resistance moments.
  double Mx[W], My[W];
  // Vertical force and geometry.
  double rho[W], Rl[W], Cz[W], a[W], b[W];
  // Carcass stiffness and relaxation lengths.
  double Cxs[W], Cys[W], sigx[W], sigy[W];
};

// The stages; `in` points at W inputs.
template <int W>
void inputs_and_limits(const MfParams& p, const EvalConfig& c, const MfInput* in, EvalState<W>& s);
template <int W>
void spin_and_rolling_radius(const MfModel& m, const EvalConfig& c, EvalState<W>& s);
template <int W>
void turn_slip(const MfParams& p, const EvalConfig& c, EvalState<W>& s);
template <int W>
void pure_fx0(const MfParams& p, const EvalConfig& c, EvalState<W>& s);
template <int W>
void pure_fy0(const MfParams& p, const EvalConfig& c, EvalState<W>& s);
template <int W>
void combined_slip(const MfParams& p, const EvalConfig& c, EvalState<W>& s);
template <int W>
void aligning_moment(const MfParams& p, const EvalConfig& c, EvalState<W>& s);
template <int W>
void overturning_and_rolling_moments(const MfParams& p, const EvalConfig& c, EvalState<W>& s);
template <int W>
void vertical_geometry(const MfModel& m, const EvalConfig& c, EvalState<W>& s);
template <int W>
void carcass_and_relaxation(const MfParams& p, const EvalConfig& c, EvalState<W>& s);

// The one effective-rolling-radius law (A3.4 / Besselink 2010 eq. 7): the drop of R_e
// below R_Omega, Fz0/Cz (D atan(B Fz/Fz0) + F Fz/Fz0), at a load already clamped to
// [0, FZMAX]; atan_BFz = atan(BREFF Fz / FNOMIN) (computed by the caller, per lane).
inline double rolling_radius_drop_m(const MfParams& p, double Fz_N, double Cz_Npm,
                                    double atan_BFz) {
  return p.FNOMIN / Cz_Npm * (p.DREFF * atan_BFz + p.FREFF * Fz_N / p.FNOMIN);
}

// Shared helpers of the stages.
constexpr double kEps = 1e-6;  // the epsilon of (4.E6a) etc.: keeps denominators non-zero
inline double sgn(double x) {
  return x >= 0.0 ? 1.0 : -1.0;
}  // sgn(0) = +1
// cos(atan(x)), exactly, without the two transcendental calls.
inline double cos_atan(double x) {
  return 1.0 / std::sqrt(1.0 + x * x);
}
inline double plus_eps(double x) {
  return x + kEps * sgn(x);
}
inline double mf_sin(double B, double C, double E, double x) {
  const double bx = B * x;
  return std::sin(C * std::atan(bx - E * (bx - std::atan(bx))));
}

}  // namespace bt::mf::stages

// Steady-state Magic Formula evaluation (MF 5.2 / PAC2002, MF 6.1, MF 6.2) in the
// TNO MF-Tyre conventions: ISO-W (TYDEX W) contact frame, SI units, inputs as the
// established MF evaluators take them (Fz, kappa, alpha, gamma, phi_t, Vx, p, omega).
//
// Sign conventions (ISO-W, x forward along the wheel-plane/road intersection, z up,
// y to the left):
//   kappa = -Vsx/|Vcx|            kappa > 0 (driving) gives Fx > 0
//   tan(alpha) = Vcy/|Vcx|        alpha > 0 gives Fy < 0 for the usual coefficients
//   gamma: inclination about x_W, right-handed: gamma > 0 leans the wheel top toward -y;
//          the camber thrust then points toward -y (Fy < 0 for the usual PKY6, PVY3 < 0)
//   phi_t (turn slip input, 1/m) = -psi_dot / Vx (yaw rate of the wheel per forward
//          distance); the turn-slip factors use the spin phi = phi_t cos(alpha) +
//          (1 - eps_gamma) Omega sin(gamma) / Vc (Pacejka 2012 eq. 4.76)
//
// Where the printed book (Pacejka 2012) and the TNO equation manual (Besselink,
// Schmeitz & Pacejka 2010, appendix; MF-Tyre/MF-Swift 6.2 equation manual) differ, the
// TNO form is used; each place is marked "TNO form" in mf_model.cpp and listed in the
// docs/magic-formula.md.
#pragma once

#include <cstddef>

#include "magicformula/mf_params.h"

namespace bt::mf {

// One operating point. Angles in radians, SI throughout.
struct MfInput {
  double Fz_N = 0.0;         // (N) vertical load (>= 0; 0 gives zero forces)
  double kappa = 0.0;        // (-) longitudinal slip
  double alpha_rad = 0.0;    // (rad) side-slip angle
  double gamma_rad = 0.0;    // (rad) inclination (camber) angle
  double phit_1pm = 0.0;     // (1/m) turn slip (used only with MfOptions::turn_slip)
  double Vx_mps = 0.0;       // (m/s) longitudinal speed of the wheel centre (contact point)
  double p_Pa = 0.0;         // (Pa) inflation pressure; 0 → the file's INFLPRES
  double omega_radps = 0.0;  // (rad/s) wheel spin; 0 → estimated from Vx, kappa and Re
};

struct MfOptions {
  bool turn_slip = false;  // evaluate the zeta factors from phi_t (else all zeta = 1)
  bool limits = true;      // clamp inputs to the [*_RANGE] limits, E <= 1, low-speed model
  bool book_slip = false;  // alpha* = tan(alpha), gamma* = sin(gamma) (Pacejka 2012 book)
  // Side the tyre is mounted on. as_file: as fitted (no mirroring). The other side:
  // evaluated mirrored (alpha, gamma, phi_t and Fy, Mx, Mz change sign).
  enum class Mount { as_file, left, right } mount = Mount::as_file;
};

// Everything an evaluation reports for one point (MFeval-style outputs).
struct MfOutput {
  double Fx_N = 0.0;              // (N) longitudinal force, combined slip
  double Fy_N = 0.0;              // (N) lateral force, combined slip
  double Mx_Nm = 0.0;             // (N m) overturning moment
  double My_Nm = 0.0;             // (N m) rolling resistance moment
  double Mz_Nm = 0.0;             // (N m) self-aligning moment, combined slip
  double Re_m = 0.0;              // (m) effective rolling radius
  double rho_m = 0.0;             // (m) vertical deflection
  double Rl_m = 0.0;              // (m) loaded radius
  double a_m = 0.0;               // (m) contact patch half length
  double b_m = 0.0;               // (m) contact patch half width
  double t_m = 0.0;               // (m) pneumatic trail (combined slip)
  double Mzr_Nm = 0.0;            // (N m) residual aligning moment (combined slip)
  double mux = 0.0;               // (-) longitudinal friction coefficient (peak, this load)
  double muy = 0.0;               // (-) lateral friction coefficient
  double Kxk_N = 0.0;             // (N) longitudinal slip stiffness dFx0/dkappa at kappa = -SHx
  double Kya_Nprad = 0.0;         // (N/rad) cornering stiffness dFy0/dalpha
  double Cx_Npm = 0.0;            // (N/m) longitudinal carcass stiffness
  double Cy_Npm = 0.0;            // (N/m) lateral carcass stiffness
  double Cz_Npm = 0.0;            // (N/m) vertical stiffness (Fz / rho)
  double sigmax_m = 0.0;          // (m) longitudinal relaxation length
  double sigmay_m = 0.0;          // (m) lateral relaxation length
  double omega_used_radps = 0.0;  // (rad/s) spin rate used (given or estimated)
  // Inputs after the limits were applied (what the formulas saw).
  double Fz_used_N = 0.0, kappa_used = 0.0, alpha_used_rad = 0.0, gamma_used_rad = 0.0;
  double p_used_Pa = 0.0;
};

// Intermediate quantities of one evaluation (for tests, plots and the transient model).
struct MfDetail {
  double Fx0_N = 0.0, Fy0_N = 0.0;                              // (N) pure-slip forces
  double Gxa = 1.0, Gyk = 1.0;                                  // (-) combined-slip weights
  double SVyk_N = 0.0;                                          // (N) kappa-induced side force
  double Bx = 0, Cx = 0, Dx_N = 0, Ex = 0, SHx = 0, SVx_N = 0;  // Fx0 factors
  double By = 0, Cy = 0, Dy_N = 0, Ey = 0, SHy = 0, SVy_N = 0;  // Fy0 factors
  double Kyg0_N = 0.0;                                          // (N/rad) camber stiffness Kygamma0
  double Mzr_pure_Nm = 0.0;                                     // (N m) residual moment (pure slip)
  double phi_1pm = 0.0;                          // (1/m) spin used by the turn-slip factors
  double zeta[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};  // turn-slip factors zeta0..zeta8
  double low_speed_factor = 1.0;                 // smooth reduction below VXLOW (1 above)
};

// Vertical force from the tyre deflection, for use on a rig.
struct MfVerticalInput {
  double deflection_m = 0.0;       // (m) rho_z = Romega - Rl (> 0 in contact)
  double deflection_rate_mps = 0;  // (m/s) d(rho_z)/dt, for VERTICAL_DAMPING
  double Fx_N = 0.0;               // (N) current longitudinal force (stiffness coupling)
  double Fy_N = 0.0;               // (N) current lateral force
  double gamma_rad = 0.0;          // (rad) inclination (6.2 camber terms)
  double omega_radps = 0.0;        // (rad/s) spin (speed growth of stiffness)
  double p_Pa = 0.0;               // (Pa) 0 → INFLPRES
};
struct MfVerticalOutput {
  double Fz_N = 0.0;           // (N) >= 0: stiffness + bottoming + damping, clipped at 0
  double stiffness_Npm = 0.0;  // (N/m) dFz/d(rho) (tangent, without damping)
};

// Prepared evaluator: derived constants are computed once from the parameters. Cheap
// to copy; evaluate() allocates nothing and is safe to call from several threads.
class MfModel {
 public:
  explicit MfModel(MfParams params);

  const MfParams& params() const { return p_; }

  // Full steady-state combined-slip evaluation of one operating point.
  MfOutput evaluate(const MfInput& in, const MfOptions& opt = {}) const;
  MfOutput evaluate(const MfInput& in, const MfOptions& opt, MfDetail* detail) const;
  // The same evaluation without the vertical deflection, loaded radius, Cz and contact
  // patch (rho_m, Rl_m, Cz_Npm, a_m, b_m left 0): what a rig needs each step, where the
  // vertical force comes from vertical_force(). All other outputs are identical.
  MfOutput evaluate_forces(const MfInput& in, const MfOptions& opt = {}) const;
  // Full evaluations of n points (what mf-eval, mf-curves and slip sweeps need): the
  // same stages over blocks of points with vector elementary functions (SLEEF, 1 ULP),
  // so each output agrees with evaluate() to rounding (docs/magic-formula.md gives the
  // measured agreement), not bit for bit. A point's result does not depend on where in
  // the batch it stands.
  void evaluate_batch(const MfInput* in, std::size_t n, MfOutput* out,
                      const MfOptions& opt = {}) const;

  // Pure-slip forces (combined-slip weights G = 1), same conventions as evaluate().
  double pure_fx_N(const MfInput& in, const MfOptions& opt = {}) const;
  double pure_fy_N(const MfInput& in, const MfOptions& opt = {}) const;

  // Vertical force from deflection: MF 6.1 (Pacejka 2012 eq. A3.3 / Besselink 2010) or
  // 6.2 stiffness law with the bottoming spring; the [DEFLECTION_LOAD_CURVE] table when
  // the file has one.
  MfVerticalOutput vertical_force(const MfVerticalInput& in) const;

  // Free-rolling radius at spin rate omega (centrifugal growth, Q_V1).
  double free_radius_m(double omega_radps) const;
  // Effective rolling radius Re = Vx / omega at free rolling for load Fz: the law the
  // evaluation uses, with its clamps (load to [0, FZMAX], pressure to [PRESMIN,
  // PRESMAX]), so above FZMAX it stays at its value at FZMAX.
  double effective_rolling_radius_m(double Fz_N, double omega_radps, double p_Pa = 0.0) const;
  // MF 6.2 extra deflection of a cambered tyre at loaded radius Rl.
  double camber_deflection_m(double Rl, double Romega, double gamma, double rho_fr) const;

  // Constants derived from the file when it leaves them 0: Q_FZ1 (from Cz0) and the
  // MF 5.2 contact-length coefficients Q_A1, Q_A2.
  double q_fz1() const { return qfz1_; }
  double q_a1() const { return qa1_; }
  double q_a2() const { return qa2_; }

 private:
  template <bool kGeometry>
  MfOutput evaluate_impl(const MfInput& in, const MfOptions& opt, MfDetail* detail) const;

  MfParams p_;
  double qfz1_ = 0.0;             // derived Q_FZ1 (from Cz0 when the file leaves it 0)
  double qa1_ = 0.0, qa2_ = 0.0;  // 5.2 contact length coefficients (derived when 0)
};

}  // namespace bt::mf

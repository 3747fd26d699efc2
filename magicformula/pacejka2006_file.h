// Reader for the thesis's own Magic Formula property file (Schmid 2011, §2.1.1 and
// appendix A.2; extension `.tire`): MATLAB-style `name = value` lines with an optional
// trailing `;`, `%` comments, SI units, the coefficient names of Pacejka (2006, 2nd ed.),
// e.g. `p_Kx1`, `lambda_muy`, `p_DyPhi1`. The values are mapped onto the TNO names of
// MfParams so that the same steady-state model (mf_model.h) evaluates them.
//
// The 2006 formulation is MF-Tyre 6.x without the inflation-pressure terms (it has the
// 6.x camber stiffness p_Ky6/p_Ky7, q_Bz9/q_Bz10, q_Dz10/q_Dz11, the turn-slip set), so
// the parameters are evaluated with the MF 6.1 equations at the file's pressure with all
// pressure coefficients zero (dp_i = 0). The parts of the 2006 form that MF 6.1 writes
// differently are kept here:
//  - vertical load F_z = p_z1 (F'_z0 / R_0) rho_z (A.5.60): a linear spring, mapped to
//    Q_FZ1 = p_z1, Q_FZ2 = 0, VERTICAL_STIFFNESS = p_z1 F'_z0 / R_0;
//    rho_z = max((R_0 - r_l) cos(gamma) + R_c (1 - cos(gamma)), 0) (A.5.61), see
//    pacejka2006_deflection_m();
//  - the effective rolling radius R_e (a constant of the file): mapped to FREFF so that
//    the 6.1 radius law gives R_e at the nominal load (DREFF = BREFF = 0);
//  - rolling resistance M_y = F_z R_0 (q_sy1 atan(V_r / V_0) + q_sy2 F_x / F'_z0) lambda_My
//    (A.5.63), which has no 6.1 counterpart: pacejka2006_rolling_resistance_Nm().
#pragma once

#include <string>

#include "magicformula/mf_params.h"

namespace bt::mf {

struct Pacejka2006File {
  MfParams params;                    // TNO names, MF 6.1 equations, no pressure terms
  double effective_rolling_radius_m;  // (m) R_e of the file
  double contour_radius_m;            // (m) R_c, radius of the circular crown contour
  double reference_speed_mps;         // (m/s) V_0
  double inflation_pressure_Pa;       // (Pa) from the header comment ("2.2bar"), else 0
};

// Parses the text of a .tire file; `file_name` is used in error messages. Throws TirError
// (mf_tir_reader.h) with "file:line: key: what" for unknown keys, malformed or
// non-finite numbers, duplicate keys, missing required keys and implausible values.
Pacejka2006File parse_pacejka2006_text(const std::string& text, const std::string& file_name);
Pacejka2006File load_pacejka2006_file(const std::string& path);

// True for names ending in ".tire" (case-insensitive): the thesis format, not TeimOrbit.
bool has_pacejka2006_extension(const std::string& path);

// Vertical deflection of the crown contour, A.5.61: loaded radius r_l measured from the
// hub to the road along the wheel plane.
double pacejka2006_deflection_m(const Pacejka2006File& f, double loaded_radius_m, double gamma_rad);

// Rolling resistance moment of A.5.63 in ISO-W (negative when rolling forward:
// it opposes the spin). V_r = R_e Omega is the forward speed of rolling.
double pacejka2006_rolling_resistance_Nm(const Pacejka2006File& f, double Fz_N, double Fx_N,
                                         double Vr_mps);

}  // namespace bt::mf

// Magic Formula tyre parameters: every coefficient under its TNO/MF-Tyre name, as read
// from a TeimOrbit (.tir) property file (mf_tir_reader.h) and converted to SI
// (m, N, rad, kg, s, Pa). The struct is const once loaded; MfModel (mf_model.h)
// evaluates it.
//
// Coefficient names are kept exactly as in the property files (PCX1, QSX4, LMUY, ...)
// so that a .tir file, the TNO equation manual and this code can be read side by side.
// The Magic Formula coefficients are dimensionless in SI-consistent files; [UNITS]
// conversion applies to the dimensional entries (radii, loads, stiffnesses, pressures,
// speeds, ranges, inertias, tables), see mf_tir_reader.h.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace bt::mf {

// Which set of equations a file is evaluated with.
//  mf52: MF 5.2 family: FITTYP 5 or 6 or 21, PROPERTY_FILE_FORMAT 'PAC2002' or 'MF_05'
//         (Pacejka 2006, 2nd ed.; the thesis's appendix A.1 form). No pressure terms.
//  mf61: FITTYP 61 (Besselink, Schmeitz & Pacejka 2010; Pacejka 2012, 3rd ed.).
//  mf62: FITTYP 62: 6.1 plus the 6.2 vertical model (camber/lateral effects on Fz,
//         loaded radius from an implicit Fz(Rl)).
enum class MfVersion { mf52, mf61, mf62 };

// Side the tyre was measured/fitted on (TYRESIDE). A tyre mounted on the other side is
// evaluated mirrored (alpha, gamma, phi_t, Fy, Mx, Mz change sign), see MfOptions.
enum class TyreSide { left, right };

// Which slip forces the file's USE_MODE asks for (MF-Tyre/Adams numbering: the units
// digit of USE_MODE). Steady state:
//  none: 0, Fz only (no Magic Formula forces or moments)
//  longitudinal: 1, Fx and My only (pure slip)
//  lateral: 2, Fy, Mx, Mz only (pure slip)
//  uncombined: 3, all channels, pure-slip forces (no combined-slip weighting)
//  combined: 4, all channels, combined slip
//  combined_turn_slip: 5 (MF 6.x numbering only), combined slip with turn slip
enum class MfSlipForces { none, longitudinal, lateral, uncombined, combined, combined_turn_slip };

// USE_MODE as read. Two numberings exist: MF 5.x/PAC2002 files give [-]1x (tens digit
// 1 = relaxation, sign - = mirrored characteristics); MF 6.x files give three digits
// (dynamics 1-5, contact method 1-5, slip forces 0-5), e.g. 124. See mf_tir_reader.cpp.
struct MfUseMode {
  int value = 4;       // USE_MODE as given (4 when absent)
  bool given = false;  // the file had USE_MODE
  MfSlipForces slip = MfSlipForces::combined;
  bool mirrored = false;  // 5.x negative USE_MODE: characteristics mirrored
  int dynamics = 1;       // 1 steady state, 2 relaxation (5.x +10, 6.x 2/3), 4-5 rigid ring
  int contact = 1;        // 6.x contact method (all reduce to flat-road point contact here)
};

constexpr double kMfNoLimit = std::numeric_limits<double>::infinity();

// One coefficient-table lookup entry (also used by the reader to fill the struct).
struct MfParams;
struct MfFieldInfo {
  const char* section;      // .tir section the key belongs to, without brackets
  const char* name;         // TNO key name
  double MfParams::*field;  // where it is stored
  double default_value;     // value when the file does not give it
  const char* dimension;    // "" dimensionless, or a combination of L F A M T P, e.g. "F/L"
};

struct MfParams {
  // --- identification ------------------------------------------------------------
  MfVersion version = MfVersion::mf61;
  int fittyp = 61;                   // FITTYP as given (0 if absent)
  std::string property_file_format;  // PROPERTY_FILE_FORMAT as given ('' if absent)
  std::string source_file;           // path the parameters were read from
  TyreSide side = TyreSide::left;    // TYRESIDE ('LEFT', or 'UNKNOWN'/absent → LEFT)
  MfUseMode use_mode;                // USE_MODE: which slip forces are evaluated
  // FE_METHOD = 'YES' (PAC2002 files): combined slip by the friction-ellipse method
  // from the pure-slip forces instead of the weighting functions G (mf_model.cpp).
  bool friction_ellipse = false;

  // --- [MODEL] -------------------------------------------------------------------
  double LONGVL = 16.7;  // (m/s) reference speed V0 of the measurements
  double VXLOW = 1.0;    // (m/s) below this |Vx| forces are smoothly reduced (low-speed model)

  // --- [DIMENSION] ---------------------------------------------------------------
  double UNLOADED_RADIUS = 0.0;  // (m) R0, free tyre radius
  double WIDTH = 0.0;            // (m) nominal section width
  double ASPECT_RATIO = 0.0;     // (-) nominal aspect ratio
  double RIM_RADIUS = 0.0;       // (m)
  double RIM_WIDTH = 0.0;        // (m)

  // --- [OPERATING_CONDITIONS] (PAC2002: [TIRE_CONDITIONS] IP / IP_NOM) ----------
  double INFLPRES = 0.0;  // (Pa) inflation pressure used when an input gives p = 0
  double NOMPRES = 0.0;   // (Pa) nominal pressure p_i0 of the fit

  // --- [INERTIA] -----------------------------------------------------------------
  double MASS = 0.0;       // (kg) tyre mass
  double IXX = 0.0;        // (kg m^2)
  double IYY = 0.0;        // (kg m^2)
  double BELT_MASS = 0.0;  // (kg)
  double BELT_IXX = 0.0;   // (kg m^2)
  double BELT_IYY = 0.0;   // (kg m^2)
  double GRAVITY = -9.81;  // (m/s^2)

  // --- [VERTICAL] ----------------------------------------------------------------
  double FNOMIN = 0.0;              // (N) nominal load Fz0
  double VERTICAL_STIFFNESS = 0.0;  // (N/m) Cz0 at nominal load and pressure
  double VERTICAL_DAMPING = 0.0;    // (N s/m)
  double MC_CONTOUR_A = 0.0;        // (-) motorcycle contour (not used)
  double MC_CONTOUR_B = 0.0;        // (-)
  double BREFF = 0.0;               // (-) effective rolling radius: low-load stiffness
  double DREFF = 0.0;               // (-) effective rolling radius: peak value
  double FREFF = 0.0;               // (-) effective rolling radius: high-load stiffness
  double Q_RE0 = 1.0;               // (-) ratio free radius / nominal radius
  double Q_V1 = 0.0;                // (-) radius growth with speed
  double Q_V2 = 0.0;                // (-) vertical stiffness growth with speed
  double Q_FZ1 = 0.0;               // (-) linear load-deflection term (derived from Cz0 if 0)
  double Q_FZ2 = 0.0;               // (-) quadratic load-deflection term
  double Q_FZ3 = 0.0;               // (-) camber term of the 6.1 book vertical model
  double Q_FCX = 0.0;               // (-) Fx influence on vertical stiffness
  double Q_FCY = 0.0;               // (-) Fy influence on vertical stiffness
  double Q_CAM = 0.0;               // (-) stiffness reduction with camber
  double PFZ1 = 0.0;                // (-) pressure effect on vertical stiffness
  double Q_FCY2 = 0.0;              // (-) 6.2: load dependency of the Fy influence
  double Q_CAM1 = 0.0;              // (-) 6.2: camber influence on stiffness (linear)
  double Q_CAM2 = 0.0;              // (-) 6.2: camber influence on stiffness (quadratic)
  double Q_CAM3 = 0.0;              // (-) 6.2: camber reduction of stiffness
  double Q_FYS1 = 0.0;              // (-) 6.2: camber/side-slip effect on stiffness
  double Q_FYS2 = 0.0;              // (-)
  double Q_FYS3 = 0.0;              // (-)
  double BOTTOM_OFFST = 0.0;        // (m) distance to rim where bottoming starts
  double BOTTOM_STIFF = 0.0;        // (N/m) stiffness of the bottomed tyre
  double BOTTOMING_RADIUS = 0.0;    // (m) PAC2002: radius at which the rim hits the road
  // Optional [DEFLECTION_LOAD_CURVE] / [BOTTOMING_CURVE] tables (pen, fz); when the
  // deflection-load table is present the vertical force is interpolated from it.
  std::vector<double> deflection_table_m;  // (m) penetration, ascending
  std::vector<double> deflection_load_N;   // (N)
  std::vector<double> bottoming_table_m;   // (m)
  std::vector<double> bottoming_load_N;    // (N)

  // --- [STRUCTURAL] --------------------------------------------------------------
  double LONGITUDINAL_STIFFNESS = 0.0;                                        // (N/m) Cx0
  double LATERAL_STIFFNESS = 0.0;                                             // (N/m) Cy0
  double YAW_STIFFNESS = 0.0;                                                 // (N m/rad)
  double FREQ_LONG = 0.0, FREQ_LAT = 0.0, FREQ_YAW = 0.0, FREQ_WINDUP = 0.0;  // (Hz)
  double DAMP_LONG = 0.0, DAMP_LAT = 0.0, DAMP_YAW = 0.0, DAMP_WINDUP = 0.0;  // (-)
  double DAMP_RESIDUAL = 0.0, DAMP_VLOW = 0.0;                                // (-)
  double Q_BVX = 0.0, Q_BVT = 0.0;                                            // (-)
  double PCFX1 = 0.0, PCFX2 = 0.0, PCFX3 = 0.0;  // (-) Cx deflection / pressure dependency
  double PCFY1 = 0.0, PCFY2 = 0.0, PCFY3 = 0.0;  // (-) Cy deflection / pressure dependency
  double PCMZ1 = 0.0;                            // (-)

  // --- [CONTACT_PATCH] -----------------------------------------------------------
  double Q_RA1 = 0.0, Q_RA2 = 0.0;  // (-) 6.x contact length: root and linear term
  double Q_RB1 = 0.0, Q_RB2 = 0.0;  // (-) 6.x contact width: root and linear term
  double Q_A1 = 0.0, Q_A2 = 0.0;    // (-) 5.2 contact length (derived from Cz0 if both 0)
  double ELLIPS_SHIFT = 0.0, ELLIPS_LENGTH = 0.0, ELLIPS_HEIGHT = 0.0, ELLIPS_ORDER = 0.0;
  double ELLIPS_MAX_STEP = 0.0, ELLIPS_NWIDTH = 0.0, ELLIPS_NLENGTH = 0.0;
  double ENV_C1 = 0.0, ENV_C2 = 0.0;

  // --- validity ranges ([*_RANGE]); absent → no limit --------------------------
  double PRESMIN = -kMfNoLimit, PRESMAX = kMfNoLimit;  // (Pa)
  double FZMIN = -kMfNoLimit, FZMAX = kMfNoLimit;      // (N)
  double KPUMIN = -kMfNoLimit, KPUMAX = kMfNoLimit;    // (-)
  double ALPMIN = -kMfNoLimit, ALPMAX = kMfNoLimit;    // (rad)
  double CAMMIN = -kMfNoLimit, CAMMAX = kMfNoLimit;    // (rad)

  // --- [SCALING_COEFFICIENTS] (all default 1, except LMUV = 0) -------------------
  double LFZO = 1, LCX = 1, LMUX = 1, LEX = 1, LKX = 1, LHX = 1, LVX = 1;
  double LCY = 1, LMUY = 1, LEY = 1, LKY = 1, LKYC = 1, LKZC = 1, LHY = 1, LVY = 1;
  double LTR = 1, LRES = 1, LXAL = 1, LYKA = 1, LVYKA = 1, LS = 1;
  double LMX = 1, LVMX = 1, LMY = 1, LMP = 1;
  double LGAX = 1, LGAY = 1, LGAZ = 1;  // 5.2: camber scaling of Fx, Fy, Mz
  double LSGKP = 1, LSGAL = 1, LGYR = 1, LCZ = 1;
  double LMUV = 0;  // friction decay with slip speed

  // --- [LONGITUDINAL_COEFFICIENTS] ----------------------------------------------
  double PCX1 = 0, PDX1 = 0, PDX2 = 0, PDX3 = 0, PEX1 = 0, PEX2 = 0, PEX3 = 0, PEX4 = 0;
  double PKX1 = 0, PKX2 = 0, PKX3 = 0, PHX1 = 0, PHX2 = 0, PVX1 = 0, PVX2 = 0;
  double PPX1 = 0, PPX2 = 0, PPX3 = 0, PPX4 = 0;
  double RBX1 = 0, RBX2 = 0, RBX3 = 0, RCX1 = 0, REX1 = 0, REX2 = 0, RHX1 = 0;
  double PTX1 = 0, PTX2 = 0, PTX3 = 0;  // 5.2 relaxation length sigma_kappa

  // --- [OVERTURNING_COEFFICIENTS] -----------------------------------------------
  double QSX1 = 0, QSX2 = 0, QSX3 = 0, QSX4 = 0, QSX5 = 0, QSX6 = 0, QSX7 = 0;
  double QSX8 = 0, QSX9 = 0, QSX10 = 0, QSX11 = 0, QSX12 = 0, QSX13 = 0, QSX14 = 0;
  double PPMX1 = 0;

  // --- [LATERAL_COEFFICIENTS] ---------------------------------------------------
  double PCY1 = 0, PDY1 = 0, PDY2 = 0, PDY3 = 0, PEY1 = 0, PEY2 = 0, PEY3 = 0, PEY4 = 0;
  double PEY5 = 0, PKY1 = 0, PKY2 = 0, PKY3 = 0, PKY4 = 2, PKY5 = 0, PKY6 = 0, PKY7 = 0;
  double PHY1 = 0, PHY2 = 0, PHY3 = 0, PVY1 = 0, PVY2 = 0, PVY3 = 0, PVY4 = 0;
  double PPY1 = 0, PPY2 = 0, PPY3 = 0, PPY4 = 0, PPY5 = 0;
  double RBY1 = 0, RBY2 = 0, RBY3 = 0, RBY4 = 0, RCY1 = 0, REY1 = 0, REY2 = 0;
  double RHY1 = 0, RHY2 = 0, RVY1 = 0, RVY2 = 0, RVY3 = 0, RVY4 = 0, RVY5 = 0, RVY6 = 0;
  double PTY1 = 0, PTY2 = 0;  // 5.2 relaxation length sigma_alpha

  // --- [ROLLING_COEFFICIENTS] ---------------------------------------------------
  double QSY1 = 0, QSY2 = 0, QSY3 = 0, QSY4 = 0, QSY5 = 0, QSY6 = 0, QSY7 = 0, QSY8 = 0;

  // --- [ALIGNING_COEFFICIENTS] --------------------------------------------------
  double QBZ1 = 0, QBZ2 = 0, QBZ3 = 0, QBZ4 = 0, QBZ5 = 0, QBZ6 = 0, QBZ9 = 0, QBZ10 = 0;
  double QCZ1 = 0, QDZ1 = 0, QDZ2 = 0, QDZ3 = 0, QDZ4 = 0, QDZ6 = 0, QDZ7 = 0, QDZ8 = 0;
  double QDZ9 = 0, QDZ10 = 0, QDZ11 = 0, QEZ1 = 0, QEZ2 = 0, QEZ3 = 0, QEZ4 = 0, QEZ5 = 0;
  double QHZ1 = 0, QHZ2 = 0, QHZ3 = 0, QHZ4 = 0, PPZ1 = 0, PPZ2 = 0;
  double SSZ1 = 0, SSZ2 = 0, SSZ3 = 0, SSZ4 = 0, QTZ1 = 0, MBELT = 0;

  // --- [TURNSLIP_COEFFICIENTS] (MF-Tyre defaults) -------------------------------
  double PDXP1 = 0.4, PDXP2 = 0, PDXP3 = 0, PKYP1 = 1;
  double PDYP1 = 0.4, PDYP2 = 0, PDYP3 = 0, PDYP4 = 0;
  double PHYP1 = 1, PHYP2 = 0.15, PHYP3 = 0, PHYP4 = -4;
  double PECP1 = 0.5, PECP2 = 0, QDTP1 = 10, QCRP1 = 0.2, QCRP2 = 0.1, QBRP1 = 0.1;
  double QDRP1 = 1, QDRP2 = 0;

  // Coefficients the .tir file did not give although the file's version evaluates
  // them, as "[SECTION] KEY = default" (filled by params_from_tir, in field order).
  // defaulted_required: the force and moment coefficients of the version's equations
  // (a file missing one is refused in strict mode); defaulted_other: the vertical,
  // structural, contact-patch, scaling and turn-slip coefficients, whose defaults are
  // the neutral MF-Tyre values.
  std::vector<std::string> defaulted_required;
  std::vector<std::string> defaulted_other;

  // Every numeric coefficient above, with its section, default and dimension.
  static const std::vector<MfFieldInfo>& fields();
  // Lookup by TNO name (nullptr when unknown), e.g. p.find("PKY1").
  const double* find(std::string_view name) const;
  double* find(std::string_view name);

  // Derived nominal values.
  double nominal_load_N() const { return FNOMIN * LFZO; }  // Fz0' = LFZO * FNOMIN
  bool has_pressure_model() const { return version != MfVersion::mf52; }
};

// How a version's equations use a coefficient (see MfParams::defaulted_required).
enum class MfCoefficientUse { required, other, unused };
MfCoefficientUse coefficient_use(const MfFieldInfo& f, MfVersion v);

// Human-readable version label ("MF 5.2 / PAC2002", "MF 6.1", "MF 6.2").
const char* version_name(MfVersion v);

}  // namespace bt::mf

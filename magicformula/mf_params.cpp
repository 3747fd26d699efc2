// Field table of MfParams: the one place that ties each TNO key to its section, its
// default (the initializer in mf_params.h) and its physical dimension for [UNITS].
#include "magicformula/mf_params.h"

#include <initializer_list>

namespace bt::mf {

const std::vector<MfFieldInfo>& MfParams::fields() {
  static const MfParams kDefaults{};
#define F(section, name, dim)                            \
  MfFieldInfo {                                          \
    section, #name, &MfParams::name, kDefaults.name, dim \
  }
  static const std::vector<MfFieldInfo> kFields = {
      F("MODEL", LONGVL, "L/T"),
      F("MODEL", VXLOW, "L/T"),
      F("DIMENSION", UNLOADED_RADIUS, "L"),
      F("DIMENSION", WIDTH, "L"),
      F("DIMENSION", ASPECT_RATIO, ""),
      F("DIMENSION", RIM_RADIUS, "L"),
      F("DIMENSION", RIM_WIDTH, "L"),
      F("OPERATING_CONDITIONS", INFLPRES, "P"),
      F("OPERATING_CONDITIONS", NOMPRES, "P"),
      F("INERTIA", MASS, "M"),
      F("INERTIA", IXX, "M*L*L"),
      F("INERTIA", IYY, "M*L*L"),
      F("INERTIA", BELT_MASS, "M"),
      F("INERTIA", BELT_IXX, "M*L*L"),
      F("INERTIA", BELT_IYY, "M*L*L"),
      F("INERTIA", GRAVITY, "L/T/T"),
      F("VERTICAL", FNOMIN, "F"),
      F("VERTICAL", VERTICAL_STIFFNESS, "F/L"),
      F("VERTICAL", VERTICAL_DAMPING, "F*T/L"),
      F("VERTICAL", MC_CONTOUR_A, ""),
      F("VERTICAL", MC_CONTOUR_B, ""),
      F("VERTICAL", BREFF, ""),
      F("VERTICAL", DREFF, ""),
      F("VERTICAL", FREFF, ""),
      F("VERTICAL", Q_RE0, ""),
      F("VERTICAL", Q_V1, ""),
      F("VERTICAL", Q_V2, ""),
      F("VERTICAL", Q_FZ1, ""),
      F("VERTICAL", Q_FZ2, ""),
      F("VERTICAL", Q_FZ3, ""),
      F("VERTICAL", Q_FCX, ""),
      F("VERTICAL", Q_FCY, ""),
      F("VERTICAL", Q_CAM, ""),
      F("VERTICAL", PFZ1, ""),
      F("VERTICAL", Q_FCY2, ""),
      F("VERTICAL", Q_CAM1, ""),
      F("VERTICAL", Q_CAM2, ""),
      F("VERTICAL", Q_CAM3, ""),
      F("VERTICAL", Q_FYS1, ""),
      F("VERTICAL", Q_FYS2, ""),
      F("VERTICAL", Q_FYS3, ""),
      F("VERTICAL", BOTTOM_OFFST, "L"),
      F("VERTICAL", BOTTOM_STIFF, "F/L"),
      F("VERTICAL", BOTTOMING_RADIUS, "L"),
      F("STRUCTURAL", LONGITUDINAL_STIFFNESS, "F/L"),
      F("STRUCTURAL", LATERAL_STIFFNESS, "F/L"),
      F("STRUCTURAL", YAW_STIFFNESS, "F*L/A"),
      F("STRUCTURAL", FREQ_LONG, "1/T"),
      F("STRUCTURAL", FREQ_LAT, "1/T"),
      F("STRUCTURAL", FREQ_YAW, "1/T"),
      F("STRUCTURAL", FREQ_WINDUP, "1/T"),
      F("STRUCTURAL", DAMP_LONG, ""),
      F("STRUCTURAL", DAMP_LAT, ""),
      F("STRUCTURAL", DAMP_YAW, ""),
      F("STRUCTURAL", DAMP_WINDUP, ""),
      F("STRUCTURAL", DAMP_RESIDUAL, ""),
      F("STRUCTURAL", DAMP_VLOW, ""),
      F("STRUCTURAL", Q_BVX, ""),
      F("STRUCTURAL", Q_BVT, ""),
      F("STRUCTURAL", PCFX1, ""),
      F("STRUCTURAL", PCFX2, ""),
      F("STRUCTURAL", PCFX3, ""),
      F("STRUCTURAL", PCFY1, ""),
      F("STRUCTURAL", PCFY2, ""),
      F("STRUCTURAL", PCFY3, ""),
      F("STRUCTURAL", PCMZ1, ""),
      F("CONTACT_PATCH", Q_RA1, ""),
      F("CONTACT_PATCH", Q_RA2, ""),
      F("CONTACT_PATCH", Q_RB1, ""),
      F("CONTACT_PATCH", Q_RB2, ""),
      F("CONTACT_PATCH", Q_A1, ""),
      F("CONTACT_PATCH", Q_A2, ""),
      F("CONTACT_PATCH", ELLIPS_SHIFT, ""),
      F("CONTACT_PATCH", ELLIPS_LENGTH, ""),
      F("CONTACT_PATCH", ELLIPS_HEIGHT, ""),
      F("CONTACT_PATCH", ELLIPS_ORDER, ""),
      F("CONTACT_PATCH", ELLIPS_MAX_STEP, "L"),
      F("CONTACT_PATCH", ELLIPS_NWIDTH, ""),
      F("CONTACT_PATCH", ELLIPS_NLENGTH, ""),
      F("CONTACT_PATCH", ENV_C1, ""),
      F("CONTACT_PATCH", ENV_C2, ""),
      F("INFLATION_PRESSURE_RANGE", PRESMIN, "P"),
      F("INFLATION_PRESSURE_RANGE", PRESMAX, "P"),
      F("VERTICAL_FORCE_RANGE", FZMIN, "F"),
      F("VERTICAL_FORCE_RANGE", FZMAX, "F"),
      F("LONG_SLIP_RANGE", KPUMIN, ""),
      F("LONG_SLIP_RANGE", KPUMAX, ""),
      F("SLIP_ANGLE_RANGE", ALPMIN, "A"),
      F("SLIP_ANGLE_RANGE", ALPMAX, "A"),
      F("INCLINATION_ANGLE_RANGE", CAMMIN, "A"),
      F("INCLINATION_ANGLE_RANGE", CAMMAX, "A"),
      F("SCALING_COEFFICIENTS", LFZO, ""),
      F("SCALING_COEFFICIENTS", LCX, ""),
      F("SCALING_COEFFICIENTS", LMUX, ""),
      F("SCALING_COEFFICIENTS", LEX, ""),
      F("SCALING_COEFFICIENTS", LKX, ""),
      F("SCALING_COEFFICIENTS", LHX, ""),
      F("SCALING_COEFFICIENTS", LVX, ""),
      F("SCALING_COEFFICIENTS", LCY, ""),
      F("SCALING_COEFFICIENTS", LMUY, ""),
      F("SCALING_COEFFICIENTS", LEY, ""),
      F("SCALING_COEFFICIENTS", LKY, ""),
      F("SCALING_COEFFICIENTS", LKYC, ""),
      F("SCALING_COEFFICIENTS", LKZC, ""),
      F("SCALING_COEFFICIENTS", LHY, ""),
      F("SCALING_COEFFICIENTS", LVY, ""),
      F("SCALING_COEFFICIENTS", LTR, ""),
      F("SCALING_COEFFICIENTS", LRES, ""),
      F("SCALING_COEFFICIENTS", LXAL, ""),
      F("SCALING_COEFFICIENTS", LYKA, ""),
      F("SCALING_COEFFICIENTS", LVYKA, ""),
      F("SCALING_COEFFICIENTS", LS, ""),
      F("SCALING_COEFFICIENTS", LMX, ""),
      F("SCALING_COEFFICIENTS", LVMX, ""),
      F("SCALING_COEFFICIENTS", LMY, ""),
      F("SCALING_COEFFICIENTS", LMP, ""),
      F("SCALING_COEFFICIENTS", LGAX, ""),
      F("SCALING_COEFFICIENTS", LGAY, ""),
      F("SCALING_COEFFICIENTS", LGAZ, ""),
      F("SCALING_COEFFICIENTS", LSGKP, ""),
      F("SCALING_COEFFICIENTS", LSGAL, ""),
      F("SCALING_COEFFICIENTS", LGYR, ""),
      F("SCALING_COEFFICIENTS", LCZ, ""),
      F("SCALING_COEFFICIENTS", LMUV, ""),
      F("LONGITUDINAL_COEFFICIENTS", PCX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PDX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PDX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PDX3, ""),
      F("LONGITUDINAL_COEFFICIENTS", PEX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PEX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PEX3, ""),
      F("LONGITUDINAL_COEFFICIENTS", PEX4, ""),
      F("LONGITUDINAL_COEFFICIENTS", PKX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PKX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PKX3, ""),
      F("LONGITUDINAL_COEFFICIENTS", PHX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PHX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PVX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PVX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PPX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PPX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PPX3, ""),
      F("LONGITUDINAL_COEFFICIENTS", PPX4, ""),
      F("LONGITUDINAL_COEFFICIENTS", RBX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", RBX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", RBX3, ""),
      F("LONGITUDINAL_COEFFICIENTS", RCX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", REX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", REX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", RHX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PTX1, ""),
      F("LONGITUDINAL_COEFFICIENTS", PTX2, ""),
      F("LONGITUDINAL_COEFFICIENTS", PTX3, ""),
      F("OVERTURNING_COEFFICIENTS", QSX1, ""),
      F("OVERTURNING_COEFFICIENTS", QSX2, ""),
      F("OVERTURNING_COEFFICIENTS", QSX3, ""),
      F("OVERTURNING_COEFFICIENTS", QSX4, ""),
      F("OVERTURNING_COEFFICIENTS", QSX5, ""),
      F("OVERTURNING_COEFFICIENTS", QSX6, ""),
      F("OVERTURNING_COEFFICIENTS", QSX7, ""),
      F("OVERTURNING_COEFFICIENTS", QSX8, ""),
      F("OVERTURNING_COEFFICIENTS", QSX9, ""),
      F("OVERTURNING_COEFFICIENTS", QSX10, ""),
      F("OVERTURNING_COEFFICIENTS", QSX11, ""),
      F("OVERTURNING_COEFFICIENTS", QSX12, ""),
      F("OVERTURNING_COEFFICIENTS", QSX13, ""),
      F("OVERTURNING_COEFFICIENTS", QSX14, ""),
      F("OVERTURNING_COEFFICIENTS", PPMX1, ""),
      F("LATERAL_COEFFICIENTS", PCY1, ""),
      F("LATERAL_COEFFICIENTS", PDY1, ""),
      F("LATERAL_COEFFICIENTS", PDY2, ""),
      F("LATERAL_COEFFICIENTS", PDY3, ""),
      F("LATERAL_COEFFICIENTS", PEY1, ""),
      F("LATERAL_COEFFICIENTS", PEY2, ""),
      F("LATERAL_COEFFICIENTS", PEY3, ""),
      F("LATERAL_COEFFICIENTS", PEY4, ""),
      F("LATERAL_COEFFICIENTS", PEY5, ""),
      F("LATERAL_COEFFICIENTS", PKY1, ""),
      F("LATERAL_COEFFICIENTS", PKY2, ""),
      F("LATERAL_COEFFICIENTS", PKY3, ""),
      F("LATERAL_COEFFICIENTS", PKY4, ""),
      F("LATERAL_COEFFICIENTS", PKY5, ""),
      F("LATERAL_COEFFICIENTS", PKY6, ""),
      F("LATERAL_COEFFICIENTS", PKY7, ""),
      F("LATERAL_COEFFICIENTS", PHY1, ""),
      F("LATERAL_COEFFICIENTS", PHY2, ""),
      F("LATERAL_COEFFICIENTS", PHY3, ""),
      F("LATERAL_COEFFICIENTS", PVY1, ""),
      F("LATERAL_COEFFICIENTS", PVY2, ""),
      F("LATERAL_COEFFICIENTS", PVY3, ""),
      F("LATERAL_COEFFICIENTS", PVY4, ""),
      F("LATERAL_COEFFICIENTS", PPY1, ""),
      F("LATERAL_COEFFICIENTS", PPY2, ""),
      F("LATERAL_COEFFICIENTS", PPY3, ""),
      F("LATERAL_COEFFICIENTS", PPY4, ""),
      F("LATERAL_COEFFICIENTS", PPY5, ""),
      F("LATERAL_COEFFICIENTS", RBY1, ""),
      F("LATERAL_COEFFICIENTS", RBY2, ""),
      F("LATERAL_COEFFICIENTS", RBY3, ""),
      F("LATERAL_COEFFICIENTS", RBY4, ""),
      F("LATERAL_COEFFICIENTS", RCY1, ""),
      F("LATERAL_COEFFICIENTS", REY1, ""),
      F("LATERAL_COEFFICIENTS", REY2, ""),
      F("LATERAL_COEFFICIENTS", RHY1, ""),
      F("LATERAL_COEFFICIENTS", RHY2, ""),
      F("LATERAL_COEFFICIENTS", RVY1, ""),
      F("LATERAL_COEFFICIENTS", RVY2, ""),
      F("LATERAL_COEFFICIENTS", RVY3, ""),
      F("LATERAL_COEFFICIENTS", RVY4, ""),
      F("LATERAL_COEFFICIENTS", RVY5, ""),
      F("LATERAL_COEFFICIENTS", RVY6, ""),
      F("LATERAL_COEFFICIENTS", PTY1, ""),
      F("LATERAL_COEFFICIENTS", PTY2, ""),
      F("ROLLING_COEFFICIENTS", QSY1, ""),
      F("ROLLING_COEFFICIENTS", QSY2, ""),
      F("ROLLING_COEFFICIENTS", QSY3, ""),
      F("ROLLING_COEFFICIENTS", QSY4, ""),
      F("ROLLING_COEFFICIENTS", QSY5, ""),
      F("ROLLING_COEFFICIENTS", QSY6, ""),
      F("ROLLING_COEFFICIENTS", QSY7, ""),
      F("ROLLING_COEFFICIENTS", QSY8, ""),
      F("ALIGNING_COEFFICIENTS", QBZ1, ""),
      F("ALIGNING_COEFFICIENTS", QBZ2, ""),
      F("ALIGNING_COEFFICIENTS", QBZ3, ""),
      F("ALIGNING_COEFFICIENTS", QBZ4, ""),
      F("ALIGNING_COEFFICIENTS", QBZ5, ""),
      F("ALIGNING_COEFFICIENTS", QBZ6, ""),
      F("ALIGNING_COEFFICIENTS", QBZ9, ""),
      F("ALIGNING_COEFFICIENTS", QBZ10, ""),
      F("ALIGNING_COEFFICIENTS", QCZ1, ""),
      F("ALIGNING_COEFFICIENTS", QDZ1, ""),
      F("ALIGNING_COEFFICIENTS", QDZ2, ""),
      F("ALIGNING_COEFFICIENTS", QDZ3, ""),
      F("ALIGNING_COEFFICIENTS", QDZ4, ""),
      F("ALIGNING_COEFFICIENTS", QDZ6, ""),
      F("ALIGNING_COEFFICIENTS", QDZ7, ""),
      F("ALIGNING_COEFFICIENTS", QDZ8, ""),
      F("ALIGNING_COEFFICIENTS", QDZ9, ""),
      F("ALIGNING_COEFFICIENTS", QDZ10, ""),
      F("ALIGNING_COEFFICIENTS", QDZ11, ""),
      F("ALIGNING_COEFFICIENTS", QEZ1, ""),
      F("ALIGNING_COEFFICIENTS", QEZ2, ""),
      F("ALIGNING_COEFFICIENTS", QEZ3, ""),
      F("ALIGNING_COEFFICIENTS", QEZ4, ""),
      F("ALIGNING_COEFFICIENTS", QEZ5, ""),
      F("ALIGNING_COEFFICIENTS", QHZ1, ""),
      F("ALIGNING_COEFFICIENTS", QHZ2, ""),
      F("ALIGNING_COEFFICIENTS", QHZ3, ""),
      F("ALIGNING_COEFFICIENTS", QHZ4, ""),
      F("ALIGNING_COEFFICIENTS", PPZ1, ""),
      F("ALIGNING_COEFFICIENTS", PPZ2, ""),
      F("ALIGNING_COEFFICIENTS", SSZ1, ""),
      F("ALIGNING_COEFFICIENTS", SSZ2, ""),
      F("ALIGNING_COEFFICIENTS", SSZ3, ""),
      F("ALIGNING_COEFFICIENTS", SSZ4, ""),
      F("ALIGNING_COEFFICIENTS", QTZ1, ""),
      F("ALIGNING_COEFFICIENTS", MBELT, ""),
      F("TURNSLIP_COEFFICIENTS", PDXP1, ""),
      F("TURNSLIP_COEFFICIENTS", PDXP2, ""),
      F("TURNSLIP_COEFFICIENTS", PDXP3, ""),
      F("TURNSLIP_COEFFICIENTS", PKYP1, ""),
      F("TURNSLIP_COEFFICIENTS", PDYP1, ""),
      F("TURNSLIP_COEFFICIENTS", PDYP2, ""),
      F("TURNSLIP_COEFFICIENTS", PDYP3, ""),
      F("TURNSLIP_COEFFICIENTS", PDYP4, ""),
      F("TURNSLIP_COEFFICIENTS", PHYP1, ""),
      F("TURNSLIP_COEFFICIENTS", PHYP2, ""),
      F("TURNSLIP_COEFFICIENTS", PHYP3, ""),
      F("TURNSLIP_COEFFICIENTS", PHYP4, ""),
      F("TURNSLIP_COEFFICIENTS", PECP1, ""),
      F("TURNSLIP_COEFFICIENTS", PECP2, ""),
      F("TURNSLIP_COEFFICIENTS", QDTP1, ""),
      F("TURNSLIP_COEFFICIENTS", QCRP1, ""),
      F("TURNSLIP_COEFFICIENTS", QCRP2, ""),
      F("TURNSLIP_COEFFICIENTS", QBRP1, ""),
      F("TURNSLIP_COEFFICIENTS", QDRP1, ""),
      F("TURNSLIP_COEFFICIENTS", QDRP2, ""),
  };
#undef F
  return kFields;
}

const double* MfParams::find(std::string_view name) const {
  for (const auto& f : fields()) {
    if (name == f.name) return &(this->*(f.field));
  }
  return nullptr;
}

double* MfParams::find(std::string_view name) {
  for (const auto& f : fields()) {
    if (name == f.name) return &(this->*(f.field));
  }
  return nullptr;
}

namespace {

bool one_of(std::string_view name, std::initializer_list<std::string_view> names) {
  for (std::string_view n : names) {
    if (name == n) return true;
  }
  return false;
}

}  // namespace

MfCoefficientUse coefficient_use(const MfFieldInfo& f, MfVersion v) {
  const std::string_view sec = f.section, key = f.name;
  const bool v52 = v == MfVersion::mf52;
  // Terms of one family only: the 5.2 relaxation lengths and camber shift, and the 6.x
  // pressure, camber-stiffness and extra moment terms.
  const bool only52 = one_of(key, {"PHY3", "PTX1", "PTX2", "PTX3", "PTY1", "PTY2", "LGAX", "LGAY",
                                   "LGAZ", "Q_A1", "Q_A2"});
  const bool only6 = one_of(
      key, {"PEY5",  "PKY4",  "PKY5",  "PKY6",  "PKY7",  "PPMX1", "PPX1", "PPX2",  "PPX3",  "PPX4",
            "PPY1",  "PPY2",  "PPY3",  "PPY4",  "PPY5",  "PPZ1",  "PPZ2", "QDZ10", "QDZ11", "QSX10",
            "QSX11", "QSX12", "QSX13", "QSX14", "QSX4",  "QSX5",  "QSX6", "QSX7",  "QSX8",  "QSX9",
            "QSY5",  "QSY6",  "QSY7",  "QSY8",  "RBX3",  "RBY4",  "PFZ1", "PCFX1", "PCFX2", "PCFX3",
            "PCFY1", "PCFY2", "PCFY3", "Q_RA1", "Q_RA2", "Q_RB1", "Q_RB2"});
  const bool only62 =
      one_of(key, {"Q_FCY2", "Q_CAM1", "Q_CAM2", "Q_CAM3", "Q_FYS1", "Q_FYS2", "Q_FYS3"});
  if ((v52 && (only6 || only62)) || (!v52 && only52) || (v == MfVersion::mf61 && only62)) {
    return MfCoefficientUse::unused;
  }
  if (one_of(sec, {"LONGITUDINAL_COEFFICIENTS", "LATERAL_COEFFICIENTS", "ALIGNING_COEFFICIENTS",
                   "OVERTURNING_COEFFICIENTS", "ROLLING_COEFFICIENTS"})) {
    // QTZ1, MBELT: gyroscopic moment of MF-Swift, not part of a steady-state evaluation;
    // QBZ6: the book's (4.E40) gamma^2 term of Bt, which the TNO form (A58) has not.
    return one_of(key, {"QTZ1", "MBELT", "QBZ6"}) ? MfCoefficientUse::unused
                                                  : MfCoefficientUse::required;
  }
  if (one_of(sec, {"SCALING_COEFFICIENTS", "TURNSLIP_COEFFICIENTS"})) {
    return one_of(key, {"LGYR", "LCZ"}) ? MfCoefficientUse::unused : MfCoefficientUse::other;
  }
  if (one_of(key, {"BREFF",
                   "DREFF",
                   "FREFF",
                   "Q_RE0",
                   "Q_V1",
                   "Q_V2",
                   "Q_FZ1",
                   "Q_FZ2",
                   "Q_FCX",
                   "Q_FCY",
                   "PFZ1",
                   "Q_FCY2",
                   "Q_CAM1",
                   "Q_CAM2",
                   "Q_CAM3",
                   "Q_FYS1",
                   "Q_FYS2",
                   "Q_FYS3",
                   "LONGITUDINAL_STIFFNESS",
                   "LATERAL_STIFFNESS",
                   "PCFX1",
                   "PCFX2",
                   "PCFX3",
                   "PCFY1",
                   "PCFY2",
                   "PCFY3",
                   "Q_RA1",
                   "Q_RA2",
                   "Q_RB1",
                   "Q_RB2",
                   "Q_A1",
                   "Q_A2"})) {
    return MfCoefficientUse::other;
  }
  return MfCoefficientUse::unused;
}

const char* version_name(MfVersion v) {
  switch (v) {
    case MfVersion::mf52:
      return "MF 5.2 / PAC2002";
    case MfVersion::mf61:
      return "MF 6.1";
    case MfVersion::mf62:
      return "MF 6.2";
  }
  return "?";
}

}  // namespace bt::mf

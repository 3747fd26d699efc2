// The one loader of Magic Formula property files: the extension picks the format.
//   .tir   TeimOrbit (MF-Tyre, Adams/Tire, Chrono, MFeval): mf_tir_reader.h
//   .tire  MATLAB-style file with the coefficient names of Pacejka 2006 (the format
//          of the thesis's tyre property file): pacejka2006_file.h
// Entry points of every parser the MF commands use (also for the fuzz targets):
//   load_property_file (this file), parse_tir_text / params_from_tir (mf_tir_reader.h,
//   .tir), parse_pacejka2006_text (pacejka2006_file.h, .tire), parse_input_grid_text
//   (mf_input_grid.h, the mf-eval input CSV).
#pragma once

#include <optional>
#include <string>

#include "magicformula/mf_params.h"
#include "magicformula/pacejka2006_file.h"

namespace bt::mf {

struct MfPropertyFile {
  std::string path;
  MfParams params;                             // TNO names, SI, what MfModel evaluates
  std::optional<Pacejka2006File> pacejka2006;  // set for .tire files (their extras)

  // "MF 6.1", "MF 6.2", "MF 5.2 / PAC2002" or the .tire format.
  std::string format_name() const;
  // Rolling resistance moment M_y: the MF's own (My_mf_Nm) for .tir files; for .tire
  // files the 2006 law (A.5.63), which MF 6.1 has no form for. Vr_mps = R_e Omega.
  double rolling_resistance_Nm(double Fz_N, double Fx_N, double Vr_mps, double My_mf_Nm) const;
};

// Loads and checks a .tir or .tire file; throws TirError ("file:line: key: what").
// strict: also refuse a .tir file that leaves out force or moment coefficients its
// FITTYP evaluates (MfParams::defaulted_required), naming the file and the keys.
MfPropertyFile load_property_file(const std::string& path, bool strict = false);

// One line listing the coefficients the file left at their defaults ("" when none):
// "FILE: N coefficient(s) its MF 6.1 equations use are not in the file, defaults
// used: [LONGITUDINAL_COEFFICIENTS] PCX1 = 0, ...; and the neutral defaults of: ...".
std::string defaulted_coefficients_report(const MfParams& p);

}  // namespace bt::mf

// Writer for TeimOrbit tyre property files (.tir): the inverse of mf_tir_reader.h for
// what MfParams holds. SI units ([UNITS] meter/newton/radian/kg/second, pressures in
// pascal), every section the version uses, FITTYP and PROPERTY_FILE_FORMAT set from the
// version, absent ranges left out. MF-Tyre, Adams/Tire, Chrono and MFeval read the
// result; load_tir(write) gives back the same parameters (round-trip test).
#pragma once

#include <string>
#include <vector>

#include "magicformula/mf_params.h"

namespace bt::mf {

// The file text. `comments` become `!` lines after the header (provenance of a fit).
std::string tir_text(const MfParams& p, const std::vector<std::string>& comments = {});
// Writes tir_text to path via path.partial and a rename; throws std::runtime_error.
void write_tir(const std::string& path, const MfParams& p,
               const std::vector<std::string>& comments = {});

}  // namespace bt::mf

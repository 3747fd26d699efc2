#include "magicformula/mf_property_file.h"

#include <vector>

#include "magicformula/mf_tir_reader.h"

namespace bt::mf {

std::string MfPropertyFile::format_name() const {
  return pacejka2006 ? "thesis .tire (Pacejka 2006, MF 6.1 equations)"
                     : version_name(params.version);
}

double MfPropertyFile::rolling_resistance_Nm(double Fz_N, double Fx_N, double Vr_mps,
                                             double My_mf_Nm) const {
  if (!pacejka2006) return My_mf_Nm;
  return pacejka2006_rolling_resistance_Nm(*pacejka2006, Fz_N, Fx_N, Vr_mps);
}

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// "FITTYP 61 (MF 6.1)" or "PROPERTY_FILE_FORMAT 'PAC2002' (MF 5.2 / PAC2002)".
std::string version_label(const MfParams& p) {
  const std::string v = std::string(" (") + version_name(p.version) + ")";
  if (p.fittyp != 0) return "FITTYP " + std::to_string(p.fittyp) + v;
  return "PROPERTY_FILE_FORMAT '" + p.property_file_format + "'" + v;
}

}  // namespace

std::string defaulted_coefficients_report(const MfParams& p) {
  if (p.defaulted_required.empty() && p.defaulted_other.empty()) return "";
  std::string s = p.source_file + ": ";
  if (!p.defaulted_required.empty()) {
    s += std::to_string(p.defaulted_required.size()) + " force/moment coefficient(s) of its " +
         version_label(p) +
         " equations are not in the file, defaults used: " + join(p.defaulted_required);
  }
  if (!p.defaulted_other.empty()) {
    s += p.defaulted_required.empty() ? "" : "; ";
    s += std::to_string(p.defaulted_other.size()) +
         " other coefficient(s) at their neutral defaults: " + join(p.defaulted_other);
  }
  return s;
}

MfPropertyFile load_property_file(const std::string& path, bool strict) {
  MfPropertyFile f;
  f.path = path;
  if (has_pacejka2006_extension(path)) {
    f.pacejka2006 = load_pacejka2006_file(path);
    f.params = f.pacejka2006->params;
  } else {
    f.params = load_tir(path);
    if (strict && !f.params.defaulted_required.empty()) {
      throw TirError(path + ": strict: " + std::to_string(f.params.defaulted_required.size()) +
                     " coefficient(s) that " + version_label(f.params) +
                     " needs are missing: " + join(f.params.defaulted_required));
    }
  }
  return f;
}

}  // namespace bt::mf

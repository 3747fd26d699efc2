#include "magicformula/mf_property_file.h"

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

MfPropertyFile load_property_file(const std::string& path) {
  MfPropertyFile f;
  f.path = path;
  if (has_pacejka2006_extension(path)) {
    f.pacejka2006 = load_pacejka2006_file(path);
    f.params = f.pacejka2006->params;
  } else {
    f.params = load_tir(path);
  }
  return f;
}

}  // namespace bt::mf

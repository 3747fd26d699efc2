#include "magicformula/mf_tir_writer.h"

#include "terrain/text_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

namespace bt::mf {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v == 0.0 ? 0.0 : v);
  return buf;
}

std::string line(const std::string& key, const std::string& value, const std::string& note = "") {
  std::string s = key;
  if (s.size() < 25) s.resize(25, ' ');
  s += "= " + value;
  if (!note.empty()) {
    if (s.size() < 48) s.resize(48, ' ');
    s += " $" + note;
  }
  return s + "\n";
}

// A 5.2 (PAC2002) file has no pressure model and no 6.x sections: those are left out
// (the 6.x sections only when every value in them is the default, so nothing a
// vendor's 5.2 file carried there is lost).
bool section_in_version(const MfParams& p, const std::string& s) {
  if (p.version != MfVersion::mf52) return true;
  if (s == "OPERATING_CONDITIONS" || s == "INFLATION_PRESSURE_RANGE") return false;
  if (s != "TURNSLIP_COEFFICIENTS" && s != "STRUCTURAL" && s != "CONTACT_PATCH" && s != "INERTIA")
    return true;
  for (const auto& f : MfParams::fields()) {
    if (f.section == s && p.*(f.field) != f.default_value) return true;
  }
  return false;
}

}  // namespace

std::string tir_text(const MfParams& p, const std::vector<std::string>& comments) {
  std::string t;
  t += "[MDI_HEADER]\n";
  t += line("FILE_TYPE", "'tir'");
  t += line("FILE_VERSION", "3.0");
  t += line("FILE_FORMAT", "'ASCII'");
  for (const auto& c : comments) t += "! " + c + "\n";
  t += "$---------------------------------------------------------------------units\n";
  t += "[UNITS]\n";
  t += line("LENGTH", "'meter'");
  t += line("FORCE", "'newton'");
  t += line("ANGLE", "'radian'");
  t += line("MASS", "'kg'");
  t += line("TIME", "'second'");
  t += "$---------------------------------------------------------------------model\n";
  t += "[MODEL]\n";
  const bool v52 = p.version == MfVersion::mf52;
  const int fittyp = v52 ? 6 : (p.version == MfVersion::mf61 ? 61 : 62);
  t += line("FITTYP", std::to_string(fittyp), "Magic Formula version");
  if (v52) t += line("PROPERTY_FILE_FORMAT", "'PAC2002'");
  t += line("USE_MODE", std::to_string(p.use_mode.given ? p.use_mode.value : 4),
            "Tyre use mode switch");
  if (p.friction_ellipse) t += line("FE_METHOD", "'YES'", "Friction-ellipse combined slip");
  t += line("TYRESIDE", p.side == TyreSide::right ? "'RIGHT'" : "'LEFT'");
  std::string section = "MODEL";
  for (const auto& f : MfParams::fields()) {
    const double v = p.*(f.field);
    if (!std::isfinite(v)) continue;  // absent range limit
    if (!section_in_version(p, f.section)) continue;
    if (section != f.section) {
      section = f.section;
      t += "$---------------------------------------------------------------------\n";
      t += "[" + section + "]\n";
    }
    t += line(f.name, num(v));
  }
  auto table = [&](const char* name, const std::vector<double>& x, const std::vector<double>& y) {
    if (x.empty()) return;
    t += '[';
    t += name;
    t += "]\n{pen fz}\n";
    for (std::size_t i = 0; i < x.size(); ++i) t += num(x[i]) + " " + num(y[i]) + "\n";
  };
  table("DEFLECTION_LOAD_CURVE", p.deflection_table_m, p.deflection_load_N);
  table("BOTTOMING_CURVE", p.bottoming_table_m, p.bottoming_load_N);
  return t;
}

void write_tir(const std::string& path, const MfParams& p,
               const std::vector<std::string>& comments) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code mk;
  if (!parent.empty()) std::filesystem::create_directories(parent, mk);
  text::write_file_atomically(path, tir_text(p, comments));
}

}  // namespace bt::mf

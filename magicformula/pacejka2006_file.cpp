#include "magicformula/pacejka2006_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "magicformula/mf_tir_reader.h"
#include "terrain/text_io.h"

namespace bt::mf {

namespace {

struct Entry {
  double value = 0.0;
  int line = 0;
};

[[noreturn]] void fail(const std::string& file, int line, const std::string& key,
                       const std::string& what) {
  std::ostringstream os;
  os << file << ":" << line << ": " << (key.empty() ? "" : key + ": ") << what;
  throw TirError(os.str());
}

using text::parse_double;
using text::trim;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The 2006 scaling-factor names (appendix A.1) and their TNO equivalents.
const std::map<std::string, std::string>& lambda_names() {
  static const std::map<std::string, std::string> m = {
      {"lambda_Fz0", "LFZO"},    {"lambda_mux", "LMUX"},  {"lambda_muy", "LMUY"},
      {"lambda_muV", "LMUV"},    {"lambda_KxKap", "LKX"}, {"lambda_KyAlp", "LKY"},
      {"lambda_Cx", "LCX"},      {"lambda_Cy", "LCY"},    {"lambda_Ex", "LEX"},
      {"lambda_Ey", "LEY"},      {"lambda_Hx", "LHX"},    {"lambda_Hy", "LHY"},
      {"lambda_Vx", "LVX"},      {"lambda_Vy", "LVY"},    {"lambda_KyGam", "LKYC"},
      {"lambda_KzGam", "LKZC"},  {"lambda_t", "LTR"},     {"lambda_Mr", "LRES"},
      {"lambda_xAlp", "LXAL"},   {"lambda_yKap", "LYKA"}, {"lambda_VyKap", "LVYKA"},
      {"lambda_s", "LS"},        {"lambda_Cz", "LCZ"},    {"lambda_Mx", "LMX"},
      {"lambda_My", "LMY"},      {"lambda_MPhi", "LMP"},  {"lambda_sigKap", "LSGKP"},
      {"lambda_sigAlp", "LSGAL"}};
  return m;
}

// Keys of the general block, handled explicitly.
const char* const kGeneral[] = {"R_0", "R_e", "R_c", "F_z0", "V_0", "C_Fx", "C_Fy", "p_z1"};

bool is_digit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}
bool is_alpha(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}

// Maps a 2006 coefficient name to its TNO name, or "" when it has none:
// p_Kx1 -> PKX1, q_Bz10 -> QBZ10, s_sz1 -> SSZ1, p_DyPhi3 -> PDYP3, p_epsGamPhi1 -> PECP1.
std::string tno_name(const std::string& key) {
  const auto& lm = lambda_names();
  if (auto it = lm.find(key); it != lm.end()) return it->second;
  const std::size_t n = key.size();
  if (n < 4 || key[1] != '_') return "";
  // p_epsGamPhi<d>
  if (n == 12 && key.compare(0, 11, "p_epsGamPhi") == 0 && is_digit(key[11]))
    return "PECP" + key.substr(11);
  // [pq]_<2 letters>Phi<d>
  if (n == 8 && (key[0] == 'p' || key[0] == 'q') && is_alpha(key[2]) && is_alpha(key[3]) &&
      key.compare(4, 3, "Phi") == 0 && is_digit(key[7])) {
    return upper(key.substr(0, 1) + key.substr(2, 2)) + "P" + key.substr(7);
  }
  // [pqrs]_<2-3 letters><1-2 digits>
  if (key[0] != 'p' && key[0] != 'q' && key[0] != 'r' && key[0] != 's') return "";
  std::size_t letters_end = 2;
  while (letters_end < n && is_alpha(key[letters_end])) ++letters_end;
  std::size_t digits_end = letters_end;
  while (digits_end < n && is_digit(key[digits_end])) ++digits_end;
  const std::size_t letters = letters_end - 2, digits = digits_end - letters_end;
  if (digits_end != n || letters < 2 || letters > 3 || digits < 1 || digits > 2) return "";
  return upper(key.substr(0, 1) + key.substr(2, letters)) + key.substr(letters_end);
}

// The inflation pressure a header comment names ("Tire: 205/60R15 91V, 2.2bar"): the
// first "<digits>[.<digits>] bar" (any case, blanks allowed before "bar"), in Pa; 0
// when there is none.
double pressure_in_comment_Pa(const std::string& c) {
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_digit(c[i]) || (i > 0 && is_digit(c[i - 1]))) continue;
    std::size_t e = i;
    while (e < n && is_digit(c[e])) ++e;
    if (e + 1 < n && c[e] == '.' && is_digit(c[e + 1])) {
      e += 2;
      while (e < n && is_digit(c[e])) ++e;
    }
    std::size_t u = e;
    while (u < n && std::isspace(static_cast<unsigned char>(c[u]))) ++u;
    double bar = 0.0;
    if (u + 3 <= n && upper(c.substr(u, 3)) == "BAR" &&
        std::from_chars(c.data() + i, c.data() + e, bar).ec == std::errc()) {
      return bar * 1e5;
    }
  }
  return 0.0;
}

}  // namespace

bool has_pacejka2006_extension(const std::string& path) {
  if (path.size() < 5) return false;
  return upper(path.substr(path.size() - 5)) == ".TIRE";
}

Pacejka2006File parse_pacejka2006_text(const std::string& text, const std::string& file_name) {
  std::map<std::string, Entry> entries;
  double pressure_Pa = 0.0;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string code = raw, comment;
    if (const auto pc = raw.find('%'); pc != std::string::npos) {
      code = raw.substr(0, pc);
      comment = raw.substr(pc + 1);
    }
    // The header names the inflation pressure ("Tire: 205/60R15 91V, 2.2bar").
    if (pressure_Pa == 0.0 && comment.find("ire") != std::string::npos) {
      pressure_Pa = pressure_in_comment_Pa(comment);
    }
    code = trim(code);
    if (code.empty()) continue;
    const auto eq = code.find('=');
    if (eq == std::string::npos)
      fail(file_name, line_no, "", "expected `name = value`, got '" + code + "'");
    const std::string key = trim(code.substr(0, eq));
    std::string val = trim(code.substr(eq + 1));
    if (!val.empty() && val.back() == ';') val = trim(val.substr(0, val.size() - 1));
    if (key.empty()) fail(file_name, line_no, "", "missing name before '='");
    const bool general =
        std::find(std::begin(kGeneral), std::end(kGeneral), key) != std::end(kGeneral);
    if (!general) {
      static const MfParams kProbe{};
      const std::string tno = tno_name(key);
      if (tno.empty() || kProbe.find(tno) == nullptr) {
        fail(file_name, line_no, key, "unknown parameter name");
      }
    }
    double v = 0.0;
    if (val.empty()) fail(file_name, line_no, key, "missing value");
    if (!parse_double(val, v))
      fail(file_name, line_no, key, "expected a number, got '" + val + "'");
    if (!std::isfinite(v)) fail(file_name, line_no, key, "value is not finite");
    if (auto it = entries.find(key); it != entries.end()) {
      fail(file_name, line_no, key,
           "given twice (first on line " + std::to_string(it->second.line) + ")");
    }
    entries[key] = {v, line_no};
  }

  const int end_line = std::max(line_no, 1);
  const auto get = [&](const std::string& key) -> const Entry& {
    const auto it = entries.find(key);
    if (it == entries.end()) fail(file_name, end_line, key, "required parameter missing");
    return it->second;
  };
  const auto positive = [&](const std::string& key) {
    const Entry& e = get(key);
    if (!(e.value > 0.0)) fail(file_name, e.line, key, "must be > 0");
    return e.value;
  };

  Pacejka2006File f;
  MfParams& p = f.params;
  p.version = MfVersion::mf61;
  p.fittyp = 0;
  p.property_file_format = "thesis .tire (Pacejka 2006)";
  p.source_file = file_name;
  p.UNLOADED_RADIUS = positive("R_0");
  if (p.UNLOADED_RADIUS > 5.0)
    fail(file_name, get("R_0").line, "R_0", "implausible radius (> 5 m)");
  f.effective_rolling_radius_m = positive("R_e");
  if (f.effective_rolling_radius_m > p.UNLOADED_RADIUS ||
      f.effective_rolling_radius_m < 0.5 * p.UNLOADED_RADIUS) {
    fail(file_name, get("R_e").line, "R_e", "must lie between R_0/2 and R_0");
  }
  f.contour_radius_m = entries.count("R_c") ? get("R_c").value : 0.0;
  if (f.contour_radius_m < 0.0 || f.contour_radius_m >= p.UNLOADED_RADIUS) {
    fail(file_name, get("R_c").line, "R_c", "must lie in [0, R_0)");
  }
  p.FNOMIN = positive("F_z0");
  f.reference_speed_mps = positive("V_0");
  p.LONGVL = f.reference_speed_mps;
  p.LONGITUDINAL_STIFFNESS = positive("C_Fx");
  p.LATERAL_STIFFNESS = positive("C_Fy");
  for (const char* k :
       {"p_Cx1", "p_Dx1", "p_Kx1", "p_Cy1", "p_Dy1", "p_Ky1", "q_Bz1", "q_Cz1", "q_Dz1"}) {
    get(k);
  }

  // Coefficients and scaling factors by name.
  for (const auto& [key, e] : entries) {
    const std::string tno = tno_name(key);
    if (tno.empty()) continue;
    double* field = p.find(tno);
    if (field == nullptr)
      fail(file_name, e.line, key, "has no counterpart " + tno + " in MfParams");
    if (key.rfind("lambda_", 0) == 0 && e.value < 0.0) {
      fail(file_name, e.line, key, "scaling factors must be >= 0");
    }
    *field = e.value;
  }
  if (!(p.PCX1 > 0.0)) fail(file_name, get("p_Cx1").line, "p_Cx1", "shape factor must be > 0");
  if (!(p.PCY1 > 0.0)) fail(file_name, get("p_Cy1").line, "p_Cy1", "shape factor must be > 0");

  // Vertical: linear spring of A.5.60 (Fz0' = lambda_Fz0 F_z0).
  const double pz1 = positive("p_z1");
  p.Q_FZ1 = pz1 * p.LFZO;
  p.Q_FZ2 = 0.0;
  p.VERTICAL_STIFFNESS = p.Q_FZ1 * p.FNOMIN / p.UNLOADED_RADIUS;
  // Effective rolling radius: Re = R0 - (Fz0/Cz) FREFF (Fz/Fz0) equals R_e at Fz0.
  p.BREFF = 0.0;
  p.DREFF = 0.0;
  p.FREFF = (p.UNLOADED_RADIUS - f.effective_rolling_radius_m) * p.VERTICAL_STIFFNESS / p.FNOMIN;
  // Rolling resistance proportional to Fz in the 6.1 law (the rig uses A.5.63 instead).
  p.QSY7 = 1.0;
  // No pressure model: evaluate at the file's own pressure (dp_i = 0).
  f.inflation_pressure_Pa = pressure_Pa;
  p.INFLPRES = pressure_Pa > 0.0 ? pressure_Pa : 2.2e5;
  p.NOMPRES = p.INFLPRES;
  return f;
}

Pacejka2006File load_pacejka2006_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TirError(path + ":0: cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_pacejka2006_text(ss.str(), path);
}

double pacejka2006_deflection_m(const Pacejka2006File& f, double loaded_radius_m,
                                double gamma_rad) {
  const double c = std::cos(gamma_rad);
  const double rho =
      (f.params.UNLOADED_RADIUS - loaded_radius_m) * c + f.contour_radius_m * (1.0 - c);
  return std::max(rho, 0.0);
}

double pacejka2006_rolling_resistance_Nm(const Pacejka2006File& f, double Fz_N, double Fx_N,
                                         double Vr_mps) {
  const MfParams& p = f.params;
  const double fz0 = p.nominal_load_N();
  const double m = Fz_N * p.UNLOADED_RADIUS *
                   (p.QSY1 * std::atan(Vr_mps / f.reference_speed_mps) + p.QSY2 * Fx_N / fz0) *
                   p.LMY;
  return -m;
}

}  // namespace bt::mf

// TeimOrbit (.tir) parsing and interpretation into MfParams.
#include "magicformula/mf_tir_reader.h"

#include <cstdio>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "terrain/text_io.h"

namespace bt::mf {
namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

using text::trim;

[[noreturn]] void fail_at(const std::string& file, int line, const std::string& what) {
  throw TirError(file + ":" + std::to_string(line) + ": " + what);
}

// Strips `$` and `!` comments that are outside quotes. Throws on an unterminated quote.
std::string strip_comment(const std::string& raw, const std::string& file, int line) {
  char quote = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const char c = raw[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '$' || c == '!') {
      return raw.substr(0, i);
    }
  }
  if (quote) fail_at(file, line, "unterminated quoted string");
  return raw;
}

// strtod over the whole token, accepting Fortran 'D' exponents.
bool parse_number(const std::string& text, double& out) {
  std::string t = trim(text);
  if (t.empty()) return false;
  for (char& c : t) {
    if (c == 'D' || c == 'd') c = 'e';
  }
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(out);
}

bool parse_row(const std::string& line, std::vector<double>& row) {
  row.clear();
  std::string s = line;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::replace(s.begin(), s.end(), '\t', ' ');
  std::istringstream is(s);
  std::string tok;
  while (is >> tok) {
    double v = 0.0;
    if (!parse_number(tok, v)) return false;
    row.push_back(v);
  }
  return !row.empty();
}

}  // namespace

const TirSection* TirDocument::find(const std::string& section) const {
  const std::string key = upper(section);
  for (const auto& s : sections) {
    if (s.name == key) return &s;
  }
  return nullptr;
}

const TirValue* TirDocument::value(const std::string& section, const std::string& key) const {
  const TirSection* s = find(section);
  if (!s) return nullptr;
  const auto it = s->values.find(upper(key));
  return it == s->values.end() ? nullptr : &it->second;
}

TirDocument parse_tir_text(const std::string& text, const std::string& file_name) {
  TirDocument doc;
  doc.file = file_name;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  // Only open_section() grows the vector, and it re-points `cur` right after.
  TirSection* cur = nullptr;
  // Whether the current section occurrence has started its own table (a repeated
  // section header with a new table replaces the earlier table: the later one wins,
  // like a repeated key).
  bool table_started = false;
  auto open_section = [&](const std::string& name) {
    for (std::size_t i = 0; i < doc.sections.size(); ++i) {
      if (doc.sections[i].name == name) {
        cur = &doc.sections[i];
        table_started = false;
        return;
      }
    }
    doc.sections.push_back(TirSection{});
    cur = &doc.sections.back();
    cur->name = name;
    cur->line = line_no;
    table_started = false;
  };
  std::vector<double> row;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(strip_comment(raw, file_name, line_no));
    if (line.empty()) continue;
    if (line.front() == '[') {
      const auto close = line.find(']');
      if (close == std::string::npos) fail_at(file_name, line_no, "section header without ']'");
      const std::string name = upper(trim(line.substr(1, close - 1)));
      if (name.empty()) fail_at(file_name, line_no, "empty section name");
      if (!trim(line.substr(close + 1)).empty()) {
        fail_at(file_name, line_no, "unexpected text after section header [" + name + "]");
      }
      open_section(name);
      continue;
    }
    const std::string where = cur ? "[" + cur->name + "] " : std::string();
    if (line.front() == '{') {
      if (line.back() != '}') fail_at(file_name, line_no, where + "table header without '}'");
      if (!cur) fail_at(file_name, line_no, "table header outside any section");
      std::istringstream is(line.substr(1, line.size() - 2));
      cur->table_columns.clear();
      std::string col;
      while (is >> col) cur->table_columns.push_back(upper(col));
      cur->table.clear();
      cur->table_lines.clear();
      table_started = true;
      continue;
    }
    const auto eq = line.find('=');
    if (eq != std::string::npos) {
      const std::string key = upper(trim(line.substr(0, eq)));
      if (key.empty()) fail_at(file_name, line_no, where + "'=' without a key");
      for (char c : key) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
          fail_at(file_name, line_no, where + "invalid key '" + key + "'");
        }
      }
      std::string val = trim(line.substr(eq + 1));
      TirValue v;
      v.line = line_no;
      if (!val.empty() && (val.front() == '\'' || val.front() == '"')) {
        const char q = val.front();
        const auto end = val.find(q, 1);
        // strip_comment guarantees a closing quote exists.
        if (!trim(val.substr(end + 1)).empty()) {
          fail_at(file_name, line_no, where + key + ": unexpected text after quoted value");
        }
        v.text = val.substr(1, end - 1);
        v.quoted = true;
      } else {
        v.text = val;
      }
      if (!cur) {
        open_section("");
      }
      cur->values[key] = v;
      continue;
    }
    // A bare numeric row: part of the current section's table.
    if (!parse_row(line, row)) {
      fail_at(file_name, line_no, where + "cannot parse line '" + line + "'");
    }
    if (!cur) fail_at(file_name, line_no, "numeric table row outside any section");
    if (!table_started) {
      // Rows of a repeated section without its own header replace the earlier table.
      cur->table.clear();
      cur->table_lines.clear();
      table_started = true;
    }
    if (!cur->table.empty() && cur->table.front().size() != row.size()) {
      fail_at(file_name, line_no,
              where + "table row has " + std::to_string(row.size()) + " values, expected " +
                  std::to_string(cur->table.front().size()));
    }
    cur->table.push_back(row);
    cur->table_lines.push_back(line_no);
  }
  return doc;
}

TirDocument parse_tir_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw TirError(path + ": cannot open tyre property file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_tir_text(ss.str(), path);
}

namespace {

struct UnitFactors {
  double L = 1, F = 1, A = 1, M = 1, T = 1, P = 1;
};

double unit_factor(const TirDocument& doc, const std::string& key,
                   const std::vector<std::pair<std::vector<const char*>, double>>& table,
                   double def, bool* given = nullptr) {
  const TirValue* v = doc.value("UNITS", key);
  if (given) *given = v != nullptr;
  if (!v) return def;
  const std::string u = upper(trim(v->text));
  for (const auto& [names, factor] : table) {
    for (const char* n : names) {
      if (u == upper(n)) return factor;
    }
  }
  fail_at(doc.file, v->line, "[UNITS] " + key + ": unknown unit '" + v->text + "'");
}

UnitFactors read_units(const TirDocument& doc) {
  UnitFactors u;
  u.L = unit_factor(doc, "LENGTH",
                    {{{"meter", "meters", "metre", "m"}, 1.0},
                     {{"millimeter", "millimeters", "millimetre", "mm"}, 1e-3},
                     {{"centimeter", "centimeters", "centimetre", "cm"}, 1e-2},
                     {{"kilometer", "kilometers", "km"}, 1e3},
                     {{"inch", "inches", "in"}, 0.0254},
                     {{"foot", "feet", "ft"}, 0.3048},
                     {{"mile", "miles"}, 1609.344}},
                    1.0);
  u.F = unit_factor(doc, "FORCE",
                    {{{"newton", "newtons", "n"}, 1.0},
                     {{"kilonewton", "kilonewtons", "kn"}, 1e3},
                     {{"pound_force", "lbf", "pound"}, 4.4482216152605},
                     {{"kilogram_force", "kgf"}, 9.80665},
                     {{"ounce_force", "ozf"}, 0.27801385095378},
                     {{"dyne", "dynes"}, 1e-5}},
                    1.0);
  u.A = unit_factor(doc, "ANGLE",
                    {{{"radian", "radians", "rad"}, 1.0},
                     {{"degree", "degrees", "deg"}, std::numbers::pi / 180.0}},
                    1.0);
  u.M = unit_factor(doc, "MASS",
                    {{{"kg", "kilogram", "kilograms"}, 1.0},
                     {{"gram", "grams", "g"}, 1e-3},
                     {{"pound_mass", "lbm"}, 0.45359237},
                     {{"tonne", "megagram", "mg", "t"}, 1e3},
                     {{"slug", "slugs"}, 14.59390294}},
                    1.0);
  u.T = unit_factor(doc, "TIME",
                    {{{"second", "seconds", "sec", "s"}, 1.0},
                     {{"millisecond", "milliseconds", "ms"}, 1e-3},
                     {{"minute", "minutes", "min"}, 60.0},
                     {{"hour", "hours", "hr", "h"}, 3600.0}},
                    1.0);
  bool p_given = false;
  u.P = unit_factor(doc, "PRESSURE",
                    {{{"pascal", "pascals", "pa", "n/m^2", "n/m2"}, 1.0},
                     {{"kilopascal", "kpa"}, 1e3},
                     {{"megapascal", "mpa"}, 1e6},
                     {{"bar"}, 1e5},
                     {{"psi"}, 6894.757293168}},
                    1.0, &p_given);
  if (!p_given) u.P = u.F / (u.L * u.L);  // consistent with force and length units
  return u;
}

// Factor for a dimension string such as "F*L/A", "M*L*L", "1/T".
double dimension_factor(const UnitFactors& u, const char* dim) {
  double f = 1.0;
  bool divide = false;
  for (const char* c = dim; *c; ++c) {
    double x = 1.0;
    switch (*c) {
      case 'L':
        x = u.L;
        break;
      case 'F':
        x = u.F;
        break;
      case 'A':
        x = u.A;
        break;
      case 'M':
        x = u.M;
        break;
      case 'T':
        x = u.T;
        break;
      case 'P':
        x = u.P;
        break;
      case '/':
        divide = true;
        continue;
      default:
        continue;  // '*', '1'
    }
    f = divide ? f / x : f * x;
    divide = false;
  }
  return f;
}

// Sections searched when a key is not in its own section: vendors place a few keys
// elsewhere (e.g. Q_A1 in [VERTICAL] or [CONTACT_PATCH]). Never [UNITS] or the header.
bool searchable_section(const std::string& name) {
  return name != "UNITS" && name != "MDI_HEADER" && !name.empty();
}

const TirValue* lookup(const TirDocument& doc, const std::string& section, const std::string& key,
                       std::string* found_in) {
  if (const TirValue* v = doc.value(section, key)) {
    *found_in = section;
    return v;
  }
  const TirValue* hit = nullptr;
  for (const auto& s : doc.sections) {
    if (!searchable_section(s.name)) continue;
    const auto it = s.values.find(key);
    if (it == s.values.end()) continue;
    if (hit) return nullptr;  // ambiguous: take none rather than guess
    hit = &it->second;
    *found_in = s.name;
  }
  return hit;
}

double number_of(const TirDocument& doc, const std::string& section, const std::string& key,
                 const TirValue& v) {
  double x = 0.0;
  if (!parse_number(v.text, x)) {
    fail_at(doc.file, v.line,
            "[" + section + "] " + key + ": expected a number, got '" + v.text + "'");
  }
  return x;
}

void read_table(const TirDocument& doc, const char* section, double lf, double ff,
                std::vector<double>& x, std::vector<double>& y) {
  const TirSection* s = doc.find(section);
  if (!s || s->table.empty()) return;
  for (std::size_t i = 0; i < s->table.size(); ++i) {
    const auto& r = s->table[i];
    if (r.size() < 2) {
      fail_at(doc.file, s->table_lines[i],
              std::string("[") + section + "] table row needs two values (pen, fz)");
    }
    if (!x.empty() && r[0] * lf <= x.back()) {
      fail_at(doc.file, s->table_lines[i],
              std::string("[") + section + "] penetration values must increase");
    }
    x.push_back(r[0] * lf);
    y.push_back(r[1] * ff);
  }
}

// USE_MODE and FE_METHOD of [MODEL]: honoured where they change a steady-state
// evaluation, refused with the reason where this engine does not implement them.
void read_use_mode(const TirDocument& doc, MfParams& p) {
  const std::string& file = doc.file;
  if (const TirValue* v = doc.value("MODEL", "USE_MODE")) {
    const double x = number_of(doc, "MODEL", "USE_MODE", *v);
    const int m = static_cast<int>(x);
    auto bad = [&](const std::string& why) {
      fail_at(file, v->line, "[MODEL] USE_MODE: " + v->text + ": " + why);
    };
    if (x != m) bad("expected an integer");
    MfUseMode& u = p.use_mode;
    u.value = m;
    u.given = true;
    const int a = m < 0 ? -m : m;
    int slip = 0;
    if (a < 100) {
      // MF 5.x / PAC2002 numbering: units digit 0-4, +10 relaxation, negative mirrored.
      slip = a % 10;
      const int tens = a / 10;
      if (slip > 4) bad("slip-force digit must be 0-4 in the MF 5.x numbering");
      if (tens > 1) bad("tens digit must be 0 (steady state) or 1 (relaxation)");
      u.dynamics = tens == 1 ? 2 : 1;
      u.mirrored = m < 0;
    } else {
      // MF 6.x numbering: dynamics, contact method, slip forces (e.g. 124). Every
      // contact method reduces to the single-point flat-road contact in a steady-state
      // evaluation; the motorcycle contour (MC_CONTOUR_A/B) is refused separately.
      if (m < 0 || a > 999) bad("expected three digits in the MF 6.x numbering (e.g. 124)");
      u.dynamics = a / 100;
      u.contact = (a / 10) % 10;
      slip = a % 10;
      if (u.dynamics < 1 || u.dynamics > 5) bad("dynamics digit must be 1-5");
      if (u.contact < 1 || u.contact > 5) bad("contact-method digit must be 1-5");
    }
    u.slip = static_cast<MfSlipForces>(slip);
  }
  if (const TirValue* v = doc.value("MODEL", "FE_METHOD")) {
    const std::string s = upper(trim(v->text));
    if (s == "YES") {
      p.friction_ellipse = true;
    } else if (s != "NO" && !s.empty()) {
      fail_at(file, v->line, "[MODEL] FE_METHOD: expected 'YES' or 'NO', got '" + v->text + "'");
    }
  }
}

// Version: FITTYP first, PROPERTY_FILE_FORMAT when FITTYP is absent.
void read_version(const TirDocument& doc, MfParams& p) {
  const std::string& file = doc.file;
  const TirValue* fittyp = doc.value("MODEL", "FITTYP");
  const TirValue* pff = doc.value("MODEL", "PROPERTY_FILE_FORMAT");
  if (pff) p.property_file_format = pff->text;
  if (fittyp) {
    const double f = number_of(doc, "MODEL", "FITTYP", *fittyp);
    p.fittyp = static_cast<int>(f);
    if (p.fittyp == 5 || p.fittyp == 6 || p.fittyp == 21) {
      p.version = MfVersion::mf52;
    } else if (p.fittyp == 61) {
      p.version = MfVersion::mf61;
    } else if (p.fittyp == 62) {
      p.version = MfVersion::mf62;
    } else {
      fail_at(file, fittyp->line,
              "[MODEL] FITTYP: unsupported Magic Formula version " + fittyp->text +
                  " (supported: 5, 6, 21 = MF 5.x/PAC2002; 61 = MF 6.1; 62 = MF 6.2)");
    }
  } else if (pff) {
    const std::string f = upper(trim(pff->text));
    p.fittyp = 0;
    if (f == "PAC2002" || f == "MF_05" || f == "MF_52" || f == "PAC_2002") {
      p.version = MfVersion::mf52;
    } else if (f == "MF_61") {
      p.version = MfVersion::mf61;
    } else if (f == "MF_62") {
      p.version = MfVersion::mf62;
    } else {
      fail_at(file, pff->line,
              "[MODEL] PROPERTY_FILE_FORMAT: '" + pff->text +
                  "' does not identify a Magic Formula version and FITTYP is absent");
    }
  } else {
    const TirSection* m = doc.find("MODEL");
    fail_at(file, m ? m->line : 1,
            "[MODEL] FITTYP: missing (and no PROPERTY_FILE_FORMAT): cannot tell the Magic "
            "Formula version");
  }
}

// Checks of what the model divides by or needs, and the pressure defaults.
void check_params(const TirDocument& doc, MfParams& p) {
  const std::string& file = doc.file;
  auto where = [&](const char* section, const char* key) {
    const TirValue* v = doc.value(section, key);
    if (v) return v->line;
    const TirSection* s = doc.find(section);
    return s ? s->line : 1;
  };
  auto require_positive = [&](const char* section, const char* key, double value) {
    if (!(value > 0.0)) {
      fail_at(file, where(section, key),
              std::string("[") + section + "] " + key +
                  (doc.value(section, key) ? ": must be > 0" : ": missing (required, > 0)"));
    }
  };
  require_positive("DIMENSION", "UNLOADED_RADIUS", p.UNLOADED_RADIUS);
  require_positive("VERTICAL", "FNOMIN", p.FNOMIN);
  require_positive("VERTICAL", "VERTICAL_STIFFNESS", p.VERTICAL_STIFFNESS);
  require_positive("MODEL", "LONGVL", p.LONGVL);
  require_positive("MODEL", "VXLOW", p.VXLOW);
  require_positive("SCALING_COEFFICIENTS", "LFZO", p.LFZO);
  if (p.version != MfVersion::mf52) {
    if (p.NOMPRES <= 0.0) require_positive("OPERATING_CONDITIONS", "NOMPRES", p.NOMPRES);
    if (p.INFLPRES <= 0.0) p.INFLPRES = p.NOMPRES;
  } else {
    // 5.2 has no pressure model: dpi is 0 whatever the pressure.
    if (p.NOMPRES <= 0.0) p.NOMPRES = p.INFLPRES > 0.0 ? p.INFLPRES : 1.0;
    if (p.INFLPRES <= 0.0) p.INFLPRES = p.NOMPRES;
  }
  auto check_range = [&](const char* section, const char* lo_key, double lo, const char* hi_key,
                         double hi) {
    if (lo > hi) {
      fail_at(file, where(section, hi_key),
              std::string("[") + section + "] " + hi_key + ": must be >= " + lo_key);
    }
  };
  check_range("INFLATION_PRESSURE_RANGE", "PRESMIN", p.PRESMIN, "PRESMAX", p.PRESMAX);
  check_range("VERTICAL_FORCE_RANGE", "FZMIN", p.FZMIN, "FZMAX", p.FZMAX);
  check_range("LONG_SLIP_RANGE", "KPUMIN", p.KPUMIN, "KPUMAX", p.KPUMAX);
  check_range("SLIP_ANGLE_RANGE", "ALPMIN", p.ALPMIN, "ALPMAX", p.ALPMAX);
  check_range("INCLINATION_ANGLE_RANGE", "CAMMIN", p.CAMMIN, "CAMMAX", p.CAMMAX);
  // The motorcycle contour moves the contact point of a cambered tyre across the
  // tread; this engine evaluates the flat-tread single-point contact only.
  for (const char* key : {"MC_CONTOUR_A", "MC_CONTOUR_B"}) {
    if (*p.find(key) != 0.0) {
      fail_at(file, where("VERTICAL", key),
              std::string("[VERTICAL] ") + key +
                  ": motorcycle contour (round cross-section contact) is not implemented; "
                  "only MC_CONTOUR_A = MC_CONTOUR_B = 0 is supported");
    }
  }
}

}  // namespace

MfParams params_from_tir(const TirDocument& doc) {
  MfParams p;
  p.source_file = doc.file;
  const UnitFactors u = read_units(doc);
  const std::string& file = doc.file;

  read_version(doc, p);

  if (const TirValue* side = doc.value("MODEL", "TYRESIDE")) {
    const std::string s = upper(trim(side->text));
    if (s == "RIGHT") {
      p.side = TyreSide::right;
    } else if (s == "LEFT" || s == "UNKNOWN" || s == "SYMMETRIC" || s.empty()) {
      p.side = TyreSide::left;
    } else {
      fail_at(file, side->line,
              "[MODEL] TYRESIDE: expected 'LEFT' or 'RIGHT', got '" + side->text + "'");
    }
  }

  read_use_mode(doc, p);

  // Numeric fields.
  for (const auto& f : MfParams::fields()) {
    std::string in;
    const TirValue* v = lookup(doc, f.section, f.name, &in);
    if (!v) {
      const MfCoefficientUse use = coefficient_use(f, p.version);
      if (use != MfCoefficientUse::unused) {
        char value[32];
        std::snprintf(value, sizeof value, "%g", f.default_value);
        (use == MfCoefficientUse::required ? p.defaulted_required : p.defaulted_other)
            .push_back(std::string("[") + f.section + "] " + f.name + " = " + value);
      }
      continue;
    }
    p.*(f.field) = number_of(doc, in, f.name, *v) * dimension_factor(u, f.dimension);
  }
  // PAC2002 names for the pressures.
  if (!doc.value("OPERATING_CONDITIONS", "INFLPRES")) {
    if (const TirValue* v = doc.value("TIRE_CONDITIONS", "IP")) {
      p.INFLPRES = number_of(doc, "TIRE_CONDITIONS", "IP", *v) * u.P;
    }
  }
  if (!doc.value("OPERATING_CONDITIONS", "NOMPRES")) {
    if (const TirValue* v = doc.value("TIRE_CONDITIONS", "IP_NOM")) {
      p.NOMPRES = number_of(doc, "TIRE_CONDITIONS", "IP_NOM", *v) * u.P;
    }
  }

  read_table(doc, "DEFLECTION_LOAD_CURVE", u.L, u.F, p.deflection_table_m, p.deflection_load_N);
  read_table(doc, "BOTTOMING_CURVE", u.L, u.F, p.bottoming_table_m, p.bottoming_load_N);

  check_params(doc, p);
  return p;
}

MfParams load_tir(const std::string& path) {
  return params_from_tir(parse_tir_file(path));
}

}  // namespace bt::mf

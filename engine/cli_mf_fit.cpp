// `beamtire mf-fit DATA.csv --version 61|62|52 [--start START.tir] --out FITTED.tir
// [--report DIR] [--columns MAP.toml]`: Magic Formula coefficients from measured
// steady-state forces (magicformula/mf_fit.h), written as a complete .tir.
#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/cli_commands.h"
#include "engine/python_scripts.h"
#include "magicformula/mf_fit.h"
#include "magicformula/mf_tir_reader.h"
#include "magicformula/mf_tir_writer.h"
#include "terrain/text_io.h"

namespace bt::engine {
namespace {

// The data columns, named as mf-eval names its inputs and outputs.
enum Col { kFz, kKappa, kAlpha, kGamma, kP, kVx, kFx, kFy, kMz, kMx, kNumCols };
constexpr const char* kColNames[kNumCols] = {"Fz_N",   "kappa", "alpha_rad", "gamma_rad", "p_Pa",
                                             "Vx_mps", "Fx_N",  "Fy_N",      "Mz_Nm",     "Mx_Nm"};
// Quantity of each column, for the units a column map may give.
enum Quantity { kForce, kSlip, kAngle, kPressure, kSpeed, kMoment };
constexpr Quantity kColQuantity[kNumCols] = {kForce, kSlip,  kAngle, kAngle,  kPressure,
                                             kSpeed, kForce, kForce, kMoment, kMoment};

const std::map<std::string, double>& units_of(Quantity q) {
  static const std::map<std::string, double> force = {
      {"N", 1.0}, {"kN", 1e3}, {"lbf", 4.4482216152605}};
  static const std::map<std::string, double> slip = {{"-", 1.0}, {"1", 1.0}, {"%", 0.01}};
  static const std::map<std::string, double> angle = {{"rad", 1.0},
                                                      {"deg", 3.14159265358979323846 / 180.0}};
  static const std::map<std::string, double> pressure = {
      {"Pa", 1.0}, {"kPa", 1e3}, {"bar", 1e5}, {"psi", 6894.757293168}};
  static const std::map<std::string, double> speed = {
      {"m/s", 1.0}, {"km/h", 1.0 / 3.6}, {"kph", 1.0 / 3.6}, {"mph", 0.44704}};
  static const std::map<std::string, double> moment = {{"Nm", 1.0},
                                                       {"N*m", 1.0},
                                                       {"kNm", 1e3},
                                                       {"lbf*ft", 1.3558179483314},
                                                       {"ft*lbf", 1.3558179483314}};
  switch (q) {
    case kForce:
      return force;
    case kSlip:
      return slip;
    case kAngle:
      return angle;
    case kPressure:
      return pressure;
    case kSpeed:
      return speed;
    case kMoment:
      return moment;
  }
  return force;
}

struct ColumnSpec {
  std::string name;     // header name in the data file
  double factor = 1.0;  // unit factor times scale
};

// --columns MAP.toml: [columns] Fz_N = "FZ" or Fz_N = { name = "FZ", unit = "kN",
// scale = -1 } (scale: an extra factor, e.g. -1 to convert a sign convention).
std::vector<ColumnSpec> read_column_map(const std::string& path) {
  std::vector<ColumnSpec> spec(kNumCols);
  for (int c = 0; c < kNumCols; ++c) spec[c].name = kColNames[c];
  if (path.empty()) return spec;
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.source().begin.line) + ": " +
                             std::string(e.description()));
  }
  const toml::table* cols = t["columns"].as_table();
  auto where = [&](const toml::node& n) {
    return path + ":" + std::to_string(n.source().begin.line) + ": ";
  };
  if (!cols) throw std::runtime_error(path + ": missing table [columns]");
  for (const auto& [k, node] : *cols) {
    const std::string key(k.str());
    int c = 0;
    while (c < kNumCols && key != kColNames[c]) ++c;
    if (c == kNumCols) {
      std::string known;
      for (const char* n : kColNames) known += std::string(" ") + n;
      throw std::runtime_error(where(node) + "[columns] " + key +
                               ": unknown column (known:" + known + ")");
    }
    if (auto s = node.value<std::string>()) {
      spec[c].name = *s;
      continue;
    }
    const toml::table* e = node.as_table();
    if (!e) {
      throw std::runtime_error(where(node) + "[columns] " + key +
                               ": expected a column name or { name, unit, scale }");
    }
    for (const auto& [ek, ev] : *e) {
      const std::string sk(ek.str());
      if (sk != "name" && sk != "unit" && sk != "scale") {
        throw std::runtime_error(where(ev) + "[columns] " + key + "." + sk +
                                 ": unknown key (name, unit, scale)");
      }
    }
    if (auto n = (*e)["name"].value<std::string>()) spec[c].name = *n;
    if (const toml::node* u = e->get("unit")) {
      const auto us = u->value<std::string>();
      const auto& table = units_of(kColQuantity[c]);
      const auto it = us ? table.find(*us) : table.end();
      if (it == table.end()) {
        std::string ok;
        for (const auto& [n, f] : table) ok += " " + n;
        throw std::runtime_error(where(*u) + "[columns] " + key +
                                 ".unit: unknown unit (accepted:" + ok + ")");
      }
      spec[c].factor *= it->second;
    }
    if (const toml::node* s = e->get("scale")) {
      const auto v = s->value<double>();
      if (!v || !std::isfinite(*v) || *v == 0.0) {
        throw std::runtime_error(where(*s) + "[columns] " + key +
                                 ".scale: expected a non-zero number");
      }
      spec[c].factor *= *v;
    }
  }
  return spec;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r\"");
    const auto b = cell.find_last_not_of(" \t\r\"");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// One skipped cell or row of the data file, for the list on stderr and in the report.
struct Skip {
  int line = 0;
  int column = 0;    // 1-based field number; 0: the whole line (wrong number of fields)
  std::string name;  // the column's header name in the data file
  std::string reason;
  std::string dropped;  // "row" or the channel whose sample was dropped
};

struct Data {
  std::vector<mf::MfMeasurement> rows;
  std::size_t skipped_nan = 0, skipped_fz = 0, skipped_malformed = 0;
  std::size_t cells_dropped = 0;  // channel samples dropped from rows that were kept
  std::vector<Skip> skips;
  bool has[kNumCols] = {};
  std::size_t skipped() const { return skipped_nan + skipped_fz + skipped_malformed; }
};

bool is_channel(int c) {
  return c == kFx || c == kFy || c == kMz || c == kMx;
}

enum class Cell { ok, missing, malformed };

// Empty, "nan"/"NaN"/"NA" and non-finite cells are missing values; other text that is
// not a whole number is malformed.
Cell parse_cell(const std::string& s, double& x) {
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0') {
    return s.empty() || s == "nan" || s == "NaN" || s == "NA" ? Cell::missing : Cell::malformed;
  }
  return std::isfinite(x) ? Cell::ok : Cell::missing;
}

// Reads one data line into `d`: a bad input cell (load, slips, camber, pressure, speed)
// drops the row, a bad measured cell only that channel's sample. With strict_rows a
// malformed cell or line is an error naming file:line:column.
void read_data_line(const std::string& path, int line_no, const std::vector<std::string>& cells,
                    std::size_t n_header, const int* idx, const std::vector<ColumnSpec>& spec,
                    bool strict_rows, Data& d) {
  auto at = [&](int column) {
    return path + ":" + std::to_string(line_no) + (column > 0 ? ":" + std::to_string(column) : "");
  };
  if (cells.size() != n_header) {
    const std::string why =
        std::to_string(cells.size()) + " fields, the header has " + std::to_string(n_header);
    if (strict_rows) throw std::runtime_error(at(0) + ": " + why + " (--strict-rows)");
    d.skips.push_back({line_no, 0, "", why, "row"});
    ++d.skipped_malformed;
    return;
  }
  double v[kNumCols];
  bool input_missing = false, input_malformed = false, channel_malformed = false;
  bool any_channel = false;  // a measured value is left
  std::vector<Skip> channel_skips;
  for (int c = 0; c < kNumCols; ++c) {
    v[c] = std::nan("");
    if (idx[c] < 0) continue;
    const std::string& text = cells[static_cast<std::size_t>(idx[c])];
    const Cell k = parse_cell(text, v[c]);
    if (k == Cell::ok) {
      v[c] *= spec[c].factor;
      any_channel = any_channel || is_channel(c);
      continue;
    }
    v[c] = std::nan("");
    const std::string why =
        k == Cell::missing ? "missing value \"" + text + "\"" : "\"" + text + "\" is not a number";
    if (k == Cell::malformed && strict_rows) {
      throw std::runtime_error(at(idx[c] + 1) + ": column '" + spec[c].name + "' (" + kColNames[c] +
                               "): " + why + " (--strict-rows)");
    }
    const bool malformed = k == Cell::malformed;
    if (is_channel(c)) {
      channel_skips.push_back({line_no, idx[c] + 1, spec[c].name, why, kColNames[c]});
      channel_malformed = channel_malformed || malformed;
    } else {
      d.skips.push_back({line_no, idx[c] + 1, spec[c].name, why, "row"});
      (malformed ? input_malformed : input_missing) = true;
    }
  }
  const bool inputs_bad = input_missing || input_malformed;
  const bool fz_bad = !inputs_bad && !(v[kFz] > 0.0);
  const bool row_dropped = inputs_bad || fz_bad || !any_channel;
  if (row_dropped) {
    for (Skip& sk : channel_skips) sk.dropped = "row";
  }
  d.skips.insert(d.skips.end(), channel_skips.begin(), channel_skips.end());
  if (fz_bad) {
    d.skips.push_back({line_no, idx[kFz] + 1, spec[kFz].name, "Fz <= 0", "row"});
    ++d.skipped_fz;
    return;
  }
  if (row_dropped) {
    const bool malformed = input_malformed || (!input_missing && channel_malformed);
    ++(malformed ? d.skipped_malformed : d.skipped_nan);
    return;
  }
  d.cells_dropped += channel_skips.size();
  mf::MfMeasurement m;
  m.in.Fz_N = v[kFz];
  m.in.kappa = v[kKappa];
  m.in.alpha_rad = v[kAlpha];
  m.in.gamma_rad = d.has[kGamma] ? v[kGamma] : 0.0;
  m.in.p_Pa = d.has[kP] ? v[kP] : 0.0;
  m.in.Vx_mps = d.has[kVx] ? v[kVx] : 0.0;
  m.Fx_N = v[kFx];
  m.Fy_N = v[kFy];
  m.Mz_Nm = v[kMz];
  m.Mx_Nm = v[kMx];
  d.rows.push_back(m);
}

Data read_data(const std::string& path, const std::vector<ColumnSpec>& spec,
               const std::string& map_path, bool strict_rows) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    header = split_csv(line);
    break;
  }
  if (header.empty()) throw std::runtime_error(path + ": empty data file (no header line)");
  Data d;
  int idx[kNumCols];
  for (int c = 0; c < kNumCols; ++c) {
    idx[c] = -1;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == spec[c].name) idx[c] = static_cast<int>(i);
    }
    d.has[c] = idx[c] >= 0;
  }
  const std::string hint = map_path.empty() ? " (map other names and units with --columns MAP.toml)"
                                            : " (mapped in " + map_path + ")";
  for (int c : {kFz, kKappa, kAlpha}) {
    if (!d.has[c]) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": missing column '" +
                               spec[c].name + "' (" + kColNames[c] + ", needed)" + hint);
    }
  }
  if (!d.has[kFx] && !d.has[kFy] && !d.has[kMz] && !d.has[kMx]) {
    throw std::runtime_error(path + ":" + std::to_string(line_no) +
                             ": no measured channel: need at least one of Fx_N, Fy_N, Mz_Nm, "
                             "Mx_Nm" +
                             hint);
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    read_data_line(path, line_no, split_csv(line), header.size(), idx, spec, strict_rows, d);
  }
  std::stable_sort(d.skips.begin(), d.skips.end(), [](const Skip& a, const Skip& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  if (d.rows.empty()) {
    throw std::runtime_error(path + ": no usable data rows (" + std::to_string(d.skipped()) +
                             " skipped)");
  }
  return d;
}

void write_text(const std::string& path, const std::string& contents) {
  text::write_file_atomically(path, contents);
}

std::string g(double v, int digits = 8) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v == 0.0 ? 0.0 : v);
  return buf;
}

}  // namespace

namespace {

struct FitArgs {
  std::string data, version, start, out, report, columns;
  int max_iterations = 100;
  bool no_plots = false;
  bool strict_rows = false;
};

constexpr std::size_t kSkipsOnStderr = 20;

std::string skip_where(const std::string& path, const Skip& sk) {
  std::string w = path + ":" + std::to_string(sk.line);
  if (sk.column > 0) w += ":" + std::to_string(sk.column) + " (" + sk.name + ")";
  return w;
}

// The first kSkipsOnStderr skipped cells and rows; all of them go to the report.
void print_skips(const std::string& path, const Data& d, const std::string& report) {
  const std::size_t n = std::min(d.skips.size(), kSkipsOnStderr);
  for (std::size_t k = 0; k < n; ++k) {
    const Skip& sk = d.skips[k];
    std::cerr << "  skipped " << skip_where(path, sk) << ": " << sk.reason << "; "
              << (sk.dropped == "row" ? "row dropped" : sk.dropped + " sample dropped") << "\n";
  }
  if (d.skips.size() > n) {
    std::cerr << "  ... " << d.skips.size() - n << " more"
              << (report.empty() ? " (--report DIR lists them all in fit_skipped.csv)"
                                 : " (all in " + report + "/fit_skipped.csv)")
              << "\n";
  }
}

std::string skips_csv(const Data& d) {
  std::string s = "line,column,name,reason,dropped\n";
  for (const Skip& sk : d.skips) {
    std::string reason = sk.reason;
    for (char& ch : reason)
      if (ch == '"') ch = '\'';  // the cell text carries no comma (it was split on them)
    s += std::to_string(sk.line) + "," + std::to_string(sk.column) + "," + sk.name + "," + reason +
         "," + sk.dropped + "\n";
  }
  return s;
}

int run_fit(const FitArgs& a) {
  const mf::MfVersion version = a.version == "52"   ? mf::MfVersion::mf52
                                : a.version == "61" ? mf::MfVersion::mf61
                                                    : mf::MfVersion::mf62;
  const auto spec = read_column_map(a.columns);
  Data d = read_data(a.data, spec, a.columns, a.strict_rows);
  mf::MfParams start;
  if (!a.start.empty()) {
    start = mf::load_tir(a.start);
    if (start.version != version) {
      std::cerr << "mf-fit: note: " << a.start << " is " << mf::version_name(start.version)
                << "; fitting it as " << mf::version_name(version) << "\n";
      if (version == mf::MfVersion::mf52 || start.version == mf::MfVersion::mf52) {
        throw std::runtime_error(a.start +
                                 ": --start must be the same family as --version (5.2 "
                                 "vs 6.x coefficients differ in meaning)");
      }
      start.version = version;
    }
  } else {
    start = mf::default_start(version, d.rows);
  }
  start.fittyp = version == mf::MfVersion::mf52 ? 6 : (version == mf::MfVersion::mf61 ? 61 : 62);
  // Rows without pressure or speed: the start's nominal values.
  for (auto& m : d.rows) {
    if (m.in.p_Pa <= 0.0) m.in.p_Pa = start.NOMPRES > 0.0 ? start.NOMPRES : start.INFLPRES;
    if (m.in.Vx_mps == 0.0) m.in.Vx_mps = start.LONGVL;
  }
  mf::MfFitOptions opt;
  opt.max_iterations = a.max_iterations;
  opt.data_start = a.start.empty();
  const mf::MfFitResult r = mf::fit_mf(d.rows, start, opt);

  std::vector<std::string> comments = {
      "Fitted by beamtire mf-fit (" + std::string(mf::version_name(version)) + ") from " +
          std::filesystem::path(a.data).filename().string() + ": " + std::to_string(d.rows.size()) +
          " rows, " + std::to_string(d.skipped()) + " skipped",
      std::string("Start values: ") + (a.start.empty() ? "generic defaults" : a.start)};
  for (const auto& gr : r.groups) {
    comments.push_back(
        gr.name + ": " + std::to_string(gr.points) + " points, RMS " + g(gr.initial_rms, 4) +
        " -> " + g(gr.final_rms, 4) + " " +
        (gr.channel == mf::MfChannel::mz || gr.channel == mf::MfChannel::mx ? "Nm" : "N"));
  }
  mf::write_tir(a.out, r.params, comments);
  mf::load_tir(a.out);  // what we write must read back

  // Summary to stderr; full report in --report.
  std::cerr << "mf-fit: " << d.rows.size() << " rows (" << d.skipped()
            << " skipped: " << d.skipped_nan << " NaN, " << d.skipped_fz << " Fz <= 0, "
            << d.skipped_malformed << " malformed; " << d.cells_dropped
            << " channel samples dropped from kept rows)\n";
  print_skips(a.data, d, a.report);
  for (const auto& gr : r.groups) {
    std::cerr << "  " << gr.name << ": " << gr.points << " points, " << gr.coefficients.size()
              << " coefficients, RMS " << g(gr.initial_rms, 4) << " -> " << g(gr.final_rms, 4)
              << ", " << gr.iterations << " iterations (" << gr.termination << ")\n";
  }
  const auto errs = mf::fit_errors(d.rows, r.params);
  for (const auto& e : errs) {
    std::cerr << "  " << mf::channel_name(e.channel) << " at " << g(e.load_N, 5) << " N: RMS "
              << g(e.rms, 4) << " (" << g(100.0 * e.rms / std::max(e.scale, 1e-12), 3)
              << " % of peak), max " << g(e.max_abs, 4) << ", " << e.points << " points\n";
  }
  std::cerr << "mf-fit: -> " << a.out << "\n";

  if (!a.report.empty()) {
    namespace fs = std::filesystem;
    fs::create_directories(a.report);
    std::string s = "channel,load_N,points,rms,max_abs,peak_abs,rms_percent_of_peak\n";
    for (const auto& e : errs) {
      s += std::string(mf::channel_name(e.channel)) + "," + g(e.load_N) + "," +
           std::to_string(e.points) + "," + g(e.rms) + "," + g(e.max_abs) + "," + g(e.scale) + "," +
           g(100.0 * e.rms / std::max(e.scale, 1e-12), 4) + "\n";
    }
    write_text(a.report + "/fit_errors.csv", s);
    s = "group,channel,points,coefficients,held,initial_rms,final_rms,iterations,termination\n";
    auto join = [](const std::vector<std::string>& v) {
      std::string o;
      for (const auto& x : v) o += (o.empty() ? "" : " ") + x;
      return o;
    };
    for (const auto& gr : r.groups) {
      std::string term = gr.termination;
      for (char& ch : term)
        if (ch == ',' || ch == '\n') ch = ';';
      s += gr.name + "," + mf::channel_name(gr.channel) + "," + std::to_string(gr.points) + "," +
           join(gr.coefficients) + "," + join(gr.held) + "," + g(gr.initial_rms) + "," +
           g(gr.final_rms) + "," + std::to_string(gr.iterations) + "," + term + "\n";
    }
    write_text(a.report + "/fit_groups.csv", s);
    s = "skipped_nan,skipped_fz,skipped_malformed,cells_dropped,rows\n" +
        std::to_string(d.skipped_nan) + "," + std::to_string(d.skipped_fz) + "," +
        std::to_string(d.skipped_malformed) + "," + std::to_string(d.cells_dropped) + "," +
        std::to_string(d.rows.size()) + "\n";
    write_text(a.report + "/fit_rows.csv", s);
    write_text(a.report + "/fit_skipped.csv", skips_csv(d));
    // Every row with the measured and the fitted values (plots).
    const mf::MfModel model(mf::without_ranges(r.params));
    s = "Fz_N,kappa,alpha_rad,gamma_rad,p_Pa,Vx_mps,Fx_N,Fy_N,Mz_Nm,Mx_Nm,Fx_fit_N,Fy_fit_N,"
        "Mz_fit_Nm,Mx_fit_Nm\n";
    for (const auto& m : d.rows) {
      const mf::MfOutput o = model.evaluate_forces(m.in, {});
      const double v[] = {m.in.Fz_N,   m.in.kappa, m.in.alpha_rad, m.in.gamma_rad, m.in.p_Pa,
                          m.in.Vx_mps, m.Fx_N,     m.Fy_N,         m.Mz_Nm,        m.Mx_Nm,
                          o.Fx_N,      o.Fy_N,     o.Mz_Nm,        o.Mx_Nm};
      for (std::size_t i = 0; i < std::size(v); ++i) {
        s += std::isfinite(v[i]) ? g(v[i], 10) : "";
        s += i + 1 < std::size(v) ? ',' : '\n';
      }
    }
    write_text(a.report + "/fit_points.csv", s);
    if (!a.no_plots) {
      const std::vector<std::string> cmd = {
          python_interpreter(), (scripts_dir() / "plot_mf.py").string(), "fit", a.report};
      std::string why;
      if (run_program(cmd, why, true) != 0) {
        std::cerr << "mf-fit: warning: plots not made (" << cmd[0] << " " << cmd[1] << " failed"
                  << (why.empty() ? "" : ": " + why)
                  << "; needs python3-matplotlib); the CSV report is complete\n";
      }
    }
    std::cerr << "mf-fit: report -> " << a.report << "\n";
  }
  return 0;
}

}  // namespace

void register_mf_fit_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "mf-fit",
      "Fit Magic Formula coefficients to measured steady-state forces (Ceres, Huber loss,\n"
      "bounds) in the groups Fx0, Fy0, Mz0, Mx, Fx, Fy and Mz combined; writes a complete\n"
      ".tir. Data columns as mf-eval names them (Fz_N, kappa, alpha_rad, gamma_rad, p_Pa,\n"
      "Vx_mps; measured Fx_N, Fy_N, Mz_Nm, Mx_Nm, any subset). A bad input cell or Fz <= 0\n"
      "skips the row, a bad measured cell only that channel's sample; each is listed\n"
      "(line, column, reason: the first 20 on stderr, all in --report). Exit status: 0\n"
      "done, 2 bad input.");
  cmd->add_option("data", a->data, "Measured data CSV")->required()->check(CLI::ExistingFile);
  cmd->add_option("--version", a->version, "Magic Formula version of the fit: 61, 62 or 52")
      ->required()
      ->check(CLI::IsMember({"61", "62", "52"}));
  cmd->add_option("--start", a->start, "Start values and dimensions (.tir)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "Fitted .tir")->required();
  cmd->add_option("--report", a->report,
                  "Directory for the report: fit_errors.csv (RMS/max per channel and load), "
                  "fit_groups.csv, fit_points.csv, PNG plots");
  cmd->add_option("--columns", a->columns,
                  "TOML column map: [columns] Fz_N = { name = \"FZ\", unit = \"kN\", scale = -1 }")
      ->check(CLI::ExistingFile);
  cmd->add_option("--max-iterations", a->max_iterations, "Solver iterations per group")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-plots", a->no_plots, "Write the CSV report only");
  cmd->add_flag("--strict-rows", a->strict_rows,
                "Refuse the data (exit 2, naming file:line:column) at the first malformed "
                "cell or line instead of skipping it; empty and NaN cells stay missing values");
  cmd->callback([a, &exit_code]() {
    try {
      exit_code = run_fit(*a);
    } catch (const std::exception& e) {
      std::cerr << "beamtire: error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace bt::engine

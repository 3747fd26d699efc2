#include "engine/sweep_case.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/run.h"
#include "engine/simulation.h"
#include "engine/tree_format.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' || c == '\r' ? ' ' : c;
  }
  return q + "\"";
}

std::optional<json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;  // unreadable: treated as not run
  }
}

std::optional<double> number_at(const json& j, const char* section, const char* key) {
  if (!j.contains(section) || !j[section].contains(key)) return std::nullopt;
  const json& v = j[section][key];
  if (!v.is_number()) return std::nullopt;
  return v.get<double>();
}

// Mean and last value of hub.csv's sinkage_m column over the rows in contact; both empty
// when the column does not exist (ground without soil) or no row is in contact.
std::pair<std::optional<double>, std::optional<double>> sinkage(const fs::path& hub) {
  std::ifstream in(hub);
  std::string line;
  if (!in || !std::getline(in, line)) return {};
  std::vector<std::string> head;
  {
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) head.push_back(c);
  }
  int col = -1, contact = -1;
  for (std::size_t k = 0; k < head.size(); ++k) {
    if (head[k] == "sinkage_m") col = static_cast<int>(k);
    if (head[k] == "contact") contact = static_cast<int>(k);
  }
  if (col < 0) return {};
  double sum = 0.0, last = 0.0;
  long n = 0;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (static_cast<int>(cells.size()) <= std::max(col, contact)) continue;
    if (contact >= 0 && cells[contact] != "1") continue;
    const double v = std::strtod(cells[col].c_str(), nullptr);
    if (!std::isfinite(v)) continue;
    sum += v;
    last = v;
    ++n;
  }
  if (n == 0) return {};
  return {sum / static_cast<double>(n), last};
}

// The dotted keys where two resolved scenarios differ, with both values as JSON text
// ("(absent)" where a side lacks the key), in key order.
struct KeyDifference {
  std::string key, recorded, now;
};
void collect_differences(const json& recorded, const json& now, const std::string& path,
                         std::vector<KeyDifference>& out) {
  if (recorded == now) return;
  if (recorded.is_object() && now.is_object()) {
    std::vector<std::string> keys;
    for (const auto& [k, v] : recorded.items()) keys.push_back(k);
    for (const auto& [k, v] : now.items()) {
      if (!recorded.contains(k)) keys.push_back(k);
    }
    for (const std::string& k : keys) {
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!recorded.contains(k)) {
        out.push_back({sub, "(absent)", now[k].dump()});
      } else if (!now.contains(k)) {
        out.push_back({sub, recorded[k].dump(), "(absent)"});
      } else {
        collect_differences(recorded[k], now[k], sub, out);
      }
    }
    return;
  }
  out.push_back({path.empty() ? "scenario" : path, recorded.dump(), now.dump()});
}

// "key 'a' was 1, is now 2; key 'b' ..." for the first few differences.
std::string describe_differences(const std::vector<KeyDifference>& diffs) {
  constexpr std::size_t kShown = 5;
  std::string s;
  for (std::size_t k = 0; k < diffs.size() && k < kShown; ++k) {
    s += (k == 0 ? "" : "; ") + std::string("key '") + diffs[k].key + "' was " + diffs[k].recorded +
         ", is now " + diffs[k].now;
  }
  if (diffs.size() > kShown) s += "; and " + std::to_string(diffs.size() - kShown) + " more";
  return s;
}

}  // namespace

const std::vector<std::string>& sweep_result_columns() {
  static const std::vector<std::string> cols = {"Fz_max_N",
                                                "Fx_absmax_N",
                                                "Fy_absmax_N",
                                                "Mz_absmax_Nm",
                                                "Fx_final_N",
                                                "Fy_final_N",
                                                "Fz_final_N",
                                                "Mz_final_Nm",
                                                "omega_final_radps",
                                                "slip_final",
                                                "slip_angle_final_rad",
                                                "sinkage_mean_m",
                                                "sinkage_final_m",
                                                "x_final_m",
                                                "y_final_m",
                                                "z_final_m",
                                                "evaluations_per_step"};
  return cols;
}

std::optional<SweepRow> read_sweep_row(int index, const std::string& case_dir) {
  const fs::path dir(case_dir);
  const std::optional<json> j = read_json(dir / kRunJson);
  if (!j || !j->is_object()) return std::nullopt;
  SweepRow row;
  row.index = index;
  row.results.assign(sweep_result_columns().size(), std::nullopt);
  row.wall_s = j->value("wall_time_s", 0.0);
  row.completed = j->value("status", std::string()) == "ok" && fs::exists(dir / kHubCsv);
  if (!row.completed) {
    row.message = j->value("error", std::string("run did not complete"));
    return row;
  }
  const auto steps = j->value("steps", 0L);
  const auto evals = number_at(*j, "newton", "tyre_evaluations");
  // Sinkage only on soil (run.json has a "soil" table); rigid ground leaves it empty even
  // if hub.csv carries a sinkage_m column of zeros.
  const auto [sink_mean, sink_final] =
      j->contains("soil") ? sinkage(dir / kHubCsv)
                          : std::pair<std::optional<double>, std::optional<double>>{};
  row.results = {number_at(*j, "peaks", "Fz_max_N"),
                 number_at(*j, "peaks", "Fx_absmax_N"),
                 number_at(*j, "peaks", "Fy_absmax_N"),
                 number_at(*j, "peaks", "Mz_absmax_Nm"),
                 number_at(*j, "final", "Fx_N"),
                 number_at(*j, "final", "Fy_N"),
                 number_at(*j, "final", "Fz_N"),
                 number_at(*j, "final", "Mz_Nm"),
                 number_at(*j, "final", "omega_radps"),
                 number_at(*j, "final", "slip"),
                 number_at(*j, "final", "slip_angle_rad"),
                 sink_mean,
                 sink_final,
                 number_at(*j, "final", "x_m"),
                 number_at(*j, "final", "y_m"),
                 number_at(*j, "final", "z_m"),
                 evals && steps > 0 ? std::optional<double>(*evals / static_cast<double>(steps))
                                    : std::nullopt};
  return row;
}

double sweep_row_bytes() {
  return sizeof(std::optional<SweepRow>) +
         static_cast<double>(sweep_result_columns().size()) * sizeof(std::optional<double>);
}

SweepRow run_sweep_case(const ScenarioDocument& base, const SweepSpec& spec, const SweepCase& c,
                        const std::string& case_dir, int threads) {
  RunOptions opt;
  opt.out_dir = case_dir;
  opt.threads = threads;
  opt.max_memory_gb = spec.max_memory_gb;
  opt.memory_share = spec.memory_share;
  opt.scenario_label =
      spec.base_path + " (case " + std::to_string(c.index) + " of " + spec.file + ")";
  opt.scenario_dir = fs::path(spec.base_path).parent_path().string();
  RunResult res;
  try {
    ScenarioDocument doc = sweep_case_document(base, c);
    std::ostringstream out, err;  // the case's own summary and error stay in its run.json
    res = run_scenario(doc, opt, out, err);
  } catch (const std::exception& e) {
    res.exit_code = 2;
    res.error = e.what();
  }
  if (std::optional<SweepRow> row = read_sweep_row(c.index, case_dir)) {
    if (!row->completed && res.exit_code == 0) row->message = "outputs incomplete";
    return *row;
  }
  SweepRow row;
  row.index = c.index;
  row.message = res.error.empty() ? "no run.json written" : res.error;
  row.wall_s = res.wall_s;
  row.results.assign(sweep_result_columns().size(), std::nullopt);
  return row;
}

bool sweep_case_completed(const ScenarioDocument& base, const SweepSpec& spec, const SweepCase& c,
                          const std::string& case_dir) {
  const std::optional<SweepRow> row = read_sweep_row(c.index, case_dir);
  if (!row || !row->completed) return false;
  // The scenario the case would resolve to now, against the one the folder ran.
  ScenarioDocument doc = sweep_case_document(base, c);
  SimulationOptions so;
  so.check_only = true;
  so.scenario_dir = fs::path(spec.base_path).parent_path().string();
  so.max_memory_gb = spec.max_memory_gb;
  so.memory_share = spec.memory_share;
  const Simulation sim(doc, so);
  std::ostringstream s;
  write_json(s, doc.resolved());
  const std::optional<json> j = read_json(fs::path(case_dir) / kRunJson);
  const json now = json::parse(s.str());
  const json recorded = j->contains("scenario") ? (*j)["scenario"] : json::object();
  std::vector<KeyDifference> diffs;
  collect_differences(recorded, now, "", diffs);
  if (!diffs.empty()) {
    throw ScenarioError(case_dir + "/" + kRunJson + ": case " + std::to_string(c.index) +
                        " was run with a different scenario than the sweep file gives now: " +
                        describe_differences(diffs) + "; sweep into a new --out directory");
  }
  return true;
}

std::string sweep_csv_header(const SweepSpec& spec) {
  std::string h = "case";
  for (const std::string& k : spec.keys) {
    h += ',';
    h += csv_field(k);
  }
  h += ",status,message,wall_time_s,worker";
  for (const std::string& k : sweep_result_columns()) {
    h += ',';
    h += k;
  }
  return h;
}

std::string sweep_csv_line(const SweepSpec& spec, const SweepRow& row) {
  std::string s = std::to_string(row.index);
  for (const std::string& v : spec.cases.at(static_cast<std::size_t>(row.index)).values) {
    s += ',';
    s += csv_field(v);
  }
  s += row.completed ? ",completed," : ",failed,";
  s += csv_field(row.message);
  s += ',';
  s += number_text(row.wall_s);
  s += ',';
  s += csv_field(row.worker);
  for (const std::optional<double>& v : row.results) {
    s += ',';
    if (v) s += number_text(*v);
  }
  return s;
}

}  // namespace bt::engine

#include "engine/sweep_file.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/simulation.h"
#include "engine/sweep_case.h"
#include "engine/tree_format.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

std::string at(const std::string& file, const toml::node* n) {
  if (n != nullptr && n->source().begin.line > 0) {
    return file + ":" + std::to_string(n->source().begin.line);
  }
  return file;
}

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw ScenarioError(where + ": key '" + key + "': " + what);
}

// The TOML text of a value, as it would follow `--set key=` (shortest round-trip floats,
// quoted strings): written by the scenario writer, so it reads back identically.
std::string toml_value_text(const toml::node& n) {
  toml::table t;
  t.insert("v", n);
  std::ostringstream s;
  write_toml(s, t);
  std::string text = s.str();
  const auto eq = text.find('=');
  text = text.substr(eq + 1);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  while (!text.empty() && text.front() == ' ') text.erase(0, 1);
  return text;
}

void check_key(const std::string& where, const std::string& owner, const std::string& key) {
  std::size_t parts = 1;
  for (const char ch : key) parts += ch == '.' ? 1 : 0;
  if (key.empty() || parts < 2 || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string::npos || key.find('=') != std::string::npos) {
    fail(where, owner, "\"" + key + "\" is not a dotted scenario key such as friction.mu");
  }
}

// One CSV record (RFC 4180 quoting: "a, b" and "" inside quotes); whitespace around
// unquoted fields is trimmed.
std::vector<std::string> split_csv(const std::string& line, bool* ok) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false, was_quoted = false;
  *ok = true;
  auto push = [&]() {
    if (!was_quoted) {
      const auto b = cur.find_first_not_of(" \t\r");
      const auto e = cur.find_last_not_of(" \t\r");
      cur = b == std::string::npos ? std::string() : cur.substr(b, e - b + 1);
    }
    out.push_back(cur);
    cur.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"' && cur.find_first_not_of(" \t") == std::string::npos) {
      cur.clear();
      quoted = was_quoted = true;
    } else if (c == ',') {
      push();
    } else {
      cur += c;
    }
  }
  if (quoted) *ok = false;
  push();
  return out;
}

// Refuses more than kMaxSweepCases cases, or cases whose list (each swept value as the
// --set text, the shown value and where it was written) exceeds the budget.
void check_case_count(terrain::SizeRequest& r, std::uint64_t n, std::size_t keys,
                      const terrain::MemoryBudget& budget) {
  if (r.factors.empty()) r.count = n;
  r.unit = "cases";
  r.unit_one = "case";
  r.max_count = kMaxSweepCases;
  r.max_count_reason = "cases a sweep may have; split it into several sweep files";
  const double per_case = sizeof(SweepCase) + sweep_row_bytes() +
                          static_cast<double>(keys) * 3.0 * (sizeof(std::string) + 32.0);
  r.total_bytes = per_case * static_cast<double>(n);
  try {
    terrain::check_size(budget, r);
  } catch (const terrain::MemoryBudgetError& e) {
    throw ScenarioError(e.what());
  }
}

void read_axes(const toml::array& axes, const std::string& file, SweepSpec& spec,
               const terrain::MemoryBudget& budget) {
  struct Axis {
    std::string key;
    std::vector<std::string> text, shown, where;
    std::string at;  // "file:line" of the axis table
  };
  std::vector<Axis> list;
  std::set<std::string> seen;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const std::string owner = "sweep.axis[" + std::to_string(k) + "]";
    const toml::table* t = axes[k].as_table();
    const std::string where = at(file, &axes[k]);
    for (const auto& [name, node] : *t) {
      if (name.str() != "key" && name.str() != "values") {
        throw ScenarioError(at(file, &node) + ": unknown key '" + owner + "." +
                            std::string(name.str()) + "'");
      }
    }
    Axis a;
    a.at = where;
    const toml::node* kn = t->get("key");
    if (kn == nullptr) fail(where, owner + ".key", "is required");
    const auto key = kn->value_exact<std::string>();
    if (!key) fail(at(file, kn), owner + ".key", "expected a string");
    check_key(at(file, kn), owner + ".key", *key);
    if (!seen.insert(*key).second) {
      fail(at(file, kn), owner + ".key", "\"" + *key + "\" is swept by an earlier axis too");
    }
    a.key = *key;
    const toml::node* vn = t->get("values");
    if (vn == nullptr) fail(where, owner + ".values", "is required");
    const toml::array* vals = vn->as_array();
    if (vals == nullptr) fail(at(file, vn), owner + ".values", "expected an array of values");
    if (vals->empty()) fail(at(file, vn), owner + ".values", "the axis has no values");
    for (const toml::node& v : *vals) {
      if (v.is_table() || v.is_date() || v.is_time() || v.is_date_time()) {
        fail(at(file, &v), owner + ".values",
             "values must be numbers, strings, booleans or arrays of them");
      }
      a.text.push_back(toml_value_text(v));
      const auto s = v.value_exact<std::string>();
      a.shown.push_back(s ? *s : a.text.back());
      // Values on one line carry that line; toml++ gives each element its own source.
      a.where.push_back(at(file, v.source().begin.line > 0 ? &v : vn));
    }
    list.push_back(std::move(a));
  }
  terrain::SizeRequest r;
  r.context = file;
  for (const Axis& a : list) {
    r.factors.push_back({a.key + " (" + a.at + ")", a.text.size()});
    spec.keys.push_back(a.key);
  }
  // 64 bits, saturating: many long axes cannot wrap around to a small count.
  const std::uint64_t n = terrain::request_count(r);
  check_case_count(r, n, spec.keys.size(), budget);
  for (std::size_t i = 0; i < n; ++i) {
    SweepCase c;
    c.index = static_cast<int>(i);
    // Row-major: the last axis varies fastest.
    std::size_t rest = i;
    std::vector<std::size_t> pick(list.size());
    for (std::size_t k = list.size(); k-- > 0;) {
      pick[k] = rest % list[k].text.size();
      rest /= list[k].text.size();
    }
    for (std::size_t k = 0; k < list.size(); ++k) {
      c.sets.push_back(list[k].key + "=" + list[k].text[pick[k]]);
      c.values.push_back(list[k].shown[pick[k]]);
      c.where.push_back(list[k].where[pick[k]]);
    }
    spec.cases.push_back(std::move(c));
  }
}

void read_cases_csv(const std::string& path, const std::string& where_key, SweepSpec& spec,
                    const terrain::MemoryBudget& budget) {
  std::ifstream in(path);
  if (!in) fail(where_key, "sweep.cases", "cannot open cases file " + path);
  std::string line;
  int lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineno);
    bool ok = true;
    std::vector<std::string> cells = split_csv(line, &ok);
    if (!ok) throw ScenarioError(where + ": unterminated quoted field");
    if (!have_header) {
      std::set<std::string> seen;
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const std::string owner = "column " + std::to_string(k + 1);
        check_key(where, owner, cells[k]);
        if (!seen.insert(cells[k]).second) {
          fail(where, cells[k], "the column appears twice in the header");
        }
      }
      spec.keys = cells;
      have_header = true;
      continue;
    }
    if (cells.size() != spec.keys.size()) {
      throw ScenarioError(where + ": " + std::to_string(cells.size()) + " values for " +
                          std::to_string(spec.keys.size()) + " columns");
    }
    if (spec.cases.size() % 1024 == 0 || spec.cases.size() + 1 > kMaxSweepCases) {
      // Checked as the table grows (its length is unknown until the end).
      terrain::SizeRequest r;
      r.context = where;
      r.count_text = "rows of the cases table " + path;
      check_case_count(r, spec.cases.size() + 1, spec.keys.size(), budget);
    }
    SweepCase c;
    c.index = static_cast<int>(spec.cases.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (cells[k].empty()) fail(where, spec.keys[k], "empty value");
      c.sets.push_back(spec.keys[k] + "=" + cells[k]);
      c.values.push_back(cells[k]);
      c.where.push_back(where);
    }
    spec.cases.push_back(std::move(c));
  }
  if (!have_header) fail(where_key, "sweep.cases", "cases file " + path + " has no header");
  if (spec.cases.empty()) fail(where_key, "sweep.cases", "cases file " + path + " has no cases");
}

// The line in the sweep file that a case's validation error points at: the value of the
// swept key the message names, else the base scenario.
std::pair<std::string, std::string> blame(const SweepSpec& spec, const SweepCase& c,
                                          const std::string& msg) {
  for (std::size_t k = 0; k < spec.keys.size(); ++k) {
    const std::string& key = spec.keys[k];
    const std::string section = key.substr(0, key.find('.'));
    if (msg.find("'" + key + "'") != std::string::npos ||
        msg.find("'" + section + "'") != std::string::npos ||
        msg.find("--set '" + c.sets[k] + "'") != std::string::npos) {
      return {c.where[k], key};
    }
  }
  return {spec.base_where, "sweep.base"};
}

}  // namespace

SweepSpec read_sweep_file(const std::string& path, const terrain::MemoryBudget& budget) {
  SweepSpec spec;
  spec.file = path;
  toml::table doc;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError(path + ": cannot open sweep file");
    std::stringstream buf;
    buf << in.rdbuf();
    try {
      doc = toml::parse(buf.str(), path);
    } catch (const toml::parse_error& e) {
      throw ScenarioError(path + ":" + std::to_string(e.source().begin.line) +
                          ": TOML syntax error: " + std::string(e.description()));
    }
  }
  for (const auto& [name, node] : doc) {
    if (name.str() != "sweep") {
      throw ScenarioError(at(path, &node) + ": unknown section or key '" + std::string(name.str()) +
                          "' (a sweep file has only [sweep])");
    }
  }
  const toml::table* sw = doc["sweep"].as_table();
  if (sw == nullptr) throw ScenarioError(path + ": section [sweep] is required");
  for (const auto& [name, node] : *sw) {
    const std::string n(name.str());
    if (n != "base" && n != "axis" && n != "cases") {
      throw ScenarioError(at(path, &node) + ": unknown key 'sweep." + n + "'");
    }
  }
  const fs::path dir = fs::path(path).parent_path();
  auto relative = [&](const std::string& p) { return (dir / p).lexically_normal().string(); };

  const toml::node* base = sw->get("base");
  if (base == nullptr) fail(at(path, sw), "sweep.base", "is required");
  const auto base_s = base->value_exact<std::string>();
  if (!base_s || base_s->empty()) fail(at(path, base), "sweep.base", "expected a file name");
  spec.base_path = relative(*base_s);
  spec.base_where = at(path, base);
  if (!fs::is_regular_file(spec.base_path)) {
    fail(spec.base_where, "sweep.base", "no such file " + spec.base_path);
  }

  const toml::node* axis = sw->get("axis");
  const toml::node* cases = sw->get("cases");
  if ((axis == nullptr) == (cases == nullptr)) {
    throw ScenarioError(at(path, sw) +
                        ": section [sweep]: give either [[sweep.axis]] tables or cases = "
                        "\"FILE.csv\", not both or neither");
  }
  if (axis != nullptr) {
    const toml::array* a = axis->as_array();
    if (a == nullptr || a->empty() || !a->is_array_of_tables()) {
      fail(at(path, axis), "sweep.axis", "expected [[sweep.axis]] tables with key and values");
    }
    read_axes(*a, path, spec, budget);
  } else {
    const auto file = cases->value_exact<std::string>();
    if (!file || file->empty()) fail(at(path, cases), "sweep.cases", "expected a file name");
    read_cases_csv(relative(*file), at(path, cases), spec, budget);
  }
  return spec;
}

ScenarioDocument sweep_base_document(const SweepSpec& spec, const std::vector<std::string>& sets) {
  ScenarioDocument doc = ScenarioDocument::from_file(spec.base_path);
  for (const std::string& s : sets) doc.apply_override(s);
  return doc;
}

ScenarioDocument sweep_case_document(const ScenarioDocument& base, const SweepCase& c) {
  ScenarioDocument doc = base;
  for (const std::string& s : c.sets) doc.apply_override(s);
  return doc;
}

void check_sweep_cases(const ScenarioDocument& base, const SweepSpec& spec) {
  SimulationOptions so;
  so.check_only = true;
  so.scenario_dir = fs::path(spec.base_path).parent_path().string();
  so.max_memory_gb = spec.max_memory_gb;
  so.memory_share = spec.memory_share;
  for (const SweepCase& c : spec.cases) {
    try {
      ScenarioDocument doc = sweep_case_document(base, c);
      const Simulation sim(doc, so);
    } catch (const std::exception& e) {
      const std::string msg = e.what();
      const auto [where, key] = blame(spec, c, msg);
      std::string values;
      for (const std::string& s : c.sets) values += (values.empty() ? "" : ", ") + s;
      throw ScenarioError(where + ": key '" + key + "': case " + std::to_string(c.index) + " (" +
                          values + "): " + msg);
    }
  }
}

std::string sweep_case_dir_name(int index, int n) {
  const int digits = std::max<int>(4, static_cast<int>(std::to_string(std::max(n - 1, 0)).size()));
  std::string s = std::to_string(index);
  return "case_" + std::string(static_cast<std::size_t>(std::max(0, digits - int(s.size()))), '0') +
         s;
}

}  // namespace bt::engine

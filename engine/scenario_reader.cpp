#include "engine/scenario_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace bt::engine {
namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    default:
      return "date/time";
  }
}

std::string join(const std::string& a, const std::string& b) {
  return a.empty() ? b : a + "." + b;
}

}  // namespace

std::string Range::text() const {
  std::ostringstream s;
  const bool lo_inf = std::isinf(lo);
  const bool hi_inf = std::isinf(hi);
  s << (lo_open || lo_inf ? "(" : "[");
  if (lo_inf) {
    s << "-inf";
  } else {
    s << lo;
  }
  s << ", ";
  if (hi_inf) {
    s << "inf";
  } else {
    s << hi;
  }
  s << (hi_open || hi_inf ? ")" : "]");
  return s.str();
}

SectionReader::SectionReader(const toml::table* tbl, std::string path, std::string file,
                             toml::table* resolved)
    : tbl_(tbl), path_(std::move(path)), file_(std::move(file)), resolved_(resolved) {}

std::string SectionReader::where(const toml::node* n) const {
  std::ostringstream s;
  s << file_;
  if (n != nullptr && n->source().begin.line > 0) {
    s << ":" << n->source().begin.line;
  } else if (n != nullptr) {
    s << " (--set)";
  } else if (tbl_ != nullptr && tbl_->source().begin.line > 0) {
    s << ":" << tbl_->source().begin.line;
  }
  return s.str();
}

std::string SectionReader::key_label(const std::string& key) const {
  const toml::node* n = tbl_ != nullptr ? tbl_->get(key) : nullptr;
  std::string s = join(path_, key) + " (";
  if (n == nullptr) return s + "default)";
  if (n->source().begin.line > 0)
    return s + file_ + ":" + std::to_string(n->source().begin.line) + ")";
  return s + "--set)";
}

void SectionReader::fail(const std::string& key, const std::string& what) const {
  const toml::node* n = tbl_ != nullptr ? tbl_->get(key) : nullptr;
  throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': " + what);
}

void SectionReader::fail_section(const std::string& what) const {
  throw ScenarioError(where(nullptr) + ": section [" + path_ + "]: " + what);
}

const toml::node* SectionReader::lookup(const std::string& key) {
  used_.insert(key);
  return tbl_ != nullptr ? tbl_->get(key) : nullptr;
}

bool SectionReader::has(const std::string& key) const {
  return tbl_ != nullptr && tbl_->contains(key);
}

void SectionReader::check_range(const std::string& key, const toml::node* n, double v,
                                const Range& r) const {
  if (!std::isfinite(v)) {
    throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': value must be finite");
  }
  if (!r.contains(v)) {
    std::ostringstream s;
    s << where(n) << ": key '" << join(path_, key) << "': value " << v << " is outside "
      << r.text();
    throw ScenarioError(s.str());
  }
}

std::optional<double> SectionReader::optional_number(const std::string& key, Range range) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return std::nullopt;
  double v = 0.0;
  if (auto f = n->value_exact<double>()) {
    v = *f;
  } else if (auto i = n->value_exact<int64_t>()) {
    v = static_cast<double>(*i);
  } else {
    throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': expected a number, got " +
                        type_name(*n));
  }
  check_range(key, n, v, range);
  if (resolved_ != nullptr) resolved_->insert_or_assign(key, v);
  return v;
}

double SectionReader::number(const std::string& key, double def, Range range) {
  if (auto v = optional_number(key, range)) return *v;
  if (resolved_ != nullptr) resolved_->insert_or_assign(key, def);
  return def;
}

double SectionReader::required_number(const std::string& key, Range range) {
  if (auto v = optional_number(key, range)) return *v;
  throw ScenarioError(where(nullptr) + ": key '" + join(path_, key) + "' is required");
}

long long SectionReader::integer(const std::string& key, long long def, long long lo,
                                 long long hi) {
  const toml::node* n = lookup(key);
  long long v = def;
  if (n != nullptr) {
    auto i = n->value_exact<int64_t>();
    if (!i) {
      throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': expected an integer, got " +
                          type_name(*n));
    }
    v = *i;
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << where(n) << ": key '" << join(path_, key) << "': value " << v << " is outside [" << lo
        << ", " << hi << "]";
      throw ScenarioError(s.str());
    }
  }
  if (resolved_ != nullptr) resolved_->insert_or_assign(key, static_cast<int64_t>(v));
  return v;
}

bool SectionReader::boolean(const std::string& key, bool def) {
  const toml::node* n = lookup(key);
  bool v = def;
  if (n != nullptr) {
    auto b = n->value_exact<bool>();
    if (!b) {
      throw ScenarioError(where(n) + ": key '" + join(path_, key) +
                          "': expected true or false, got " + type_name(*n));
    }
    v = *b;
  }
  if (resolved_ != nullptr) resolved_->insert_or_assign(key, v);
  return v;
}

std::optional<std::string> SectionReader::optional_string(const std::string& key) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return std::nullopt;
  auto s = n->value_exact<std::string>();
  if (!s) {
    throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': expected a string, got " +
                        type_name(*n));
  }
  if (resolved_ != nullptr) resolved_->insert_or_assign(key, *s);
  return *s;
}

std::string SectionReader::string(const std::string& key, const std::string& def,
                                  const std::vector<std::string>& choices) {
  std::string v = def;
  if (auto s = optional_string(key)) v = *s;
  if (!choices.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& c : choices) {
      ok = ok || c == v;
      list += (list.empty() ? "" : " | ") + ("\"" + c + "\"");
    }
    if (!ok) {
      throw ScenarioError(where(tbl_ ? tbl_->get(key) : nullptr) + ": key '" + join(path_, key) +
                          "': \"" + v + "\" is not one of " + list);
    }
  }
  if (resolved_ != nullptr) resolved_->insert_or_assign(key, v);
  return v;
}

std::vector<double> SectionReader::numbers(const std::string& key, const std::vector<double>& def,
                                           std::size_t size) {
  const toml::node* n = lookup(key);
  std::vector<double> v = def;
  if (n != nullptr) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != size) {
      throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': expected an array of " +
                          std::to_string(size) + " numbers");
    }
    v.clear();
    for (const toml::node& e : *a) {
      if (auto f = e.value<double>()) {
        if (!std::isfinite(*f)) {
          throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': values must be finite");
        }
        v.push_back(*f);
      } else {
        throw ScenarioError(where(n) + ": key '" + join(path_, key) +
                            "': array element is not a number");
      }
    }
  }
  if (resolved_ != nullptr) {
    toml::array out;
    for (double x : v) out.push_back(x);
    resolved_->insert_or_assign(key, std::move(out));
  }
  return v;
}

std::vector<double> SectionReader::number_list(const std::string& key, std::size_t min_size) {
  const toml::node* n = lookup(key);
  std::vector<double> v;
  if (n == nullptr) return v;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() < min_size) {
    throw ScenarioError(where(n) + ": key '" + join(path_, key) +
                        "': expected an array of at least " + std::to_string(min_size) +
                        " numbers");
  }
  for (const toml::node& e : *a) {
    const auto f = e.value<double>();
    if (!f) {
      throw ScenarioError(where(n) + ": key '" + join(path_, key) +
                          "': array element is not a number");
    }
    if (!std::isfinite(*f)) {
      throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': values must be finite");
    }
    v.push_back(*f);
  }
  if (resolved_ != nullptr) {
    toml::array out;
    for (double x : v) out.push_back(x);
    resolved_->insert_or_assign(key, std::move(out));
  }
  return v;
}

SectionReader SectionReader::section(const std::string& key) {
  const toml::node* n = lookup(key);
  const toml::table* sub = nullptr;
  if (n != nullptr) {
    sub = n->as_table();
    if (sub == nullptr) {
      throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': expected a table, got " +
                          type_name(*n));
    }
  }
  toml::table* res = nullptr;
  if (resolved_ != nullptr) {
    resolved_->insert_or_assign(key, toml::table{});
    res = resolved_->get(key)->as_table();
  }
  return SectionReader(sub, join(path_, key), file_, res);
}

std::vector<SectionReader> SectionReader::table_array(const std::string& key) {
  const toml::node* n = lookup(key);
  std::vector<SectionReader> out;
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    throw ScenarioError(where(n) + ": key '" + join(path_, key) + "': expected an array of tables");
  }
  toml::array* res = nullptr;
  if (resolved_ != nullptr) {
    toml::array tmp;
    for (std::size_t k = 0; k < a->size(); ++k) tmp.push_back(toml::table{});
    resolved_->insert_or_assign(key, std::move(tmp));
    res = resolved_->get(key)->as_array();
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    out.emplace_back((*a)[k].as_table(), join(path_, key) + "[" + std::to_string(k) + "]", file_,
                     res != nullptr ? (*res)[k].as_table() : nullptr);
  }
  return out;
}

void SectionReader::finish() const {
  if (tbl_ == nullptr) return;
  for (const auto& [k, node] : *tbl_) {
    const std::string key(k.str());
    if (used_.count(key) == 0) {
      throw ScenarioError(where(&node) + ": unknown key '" + join(path_, key) + "'");
    }
  }
}

ScenarioDocument ScenarioDocument::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::stringstream buf;
  buf << in.rdbuf();
  return from_string(buf.str(), path);
}

ScenarioDocument ScenarioDocument::from_string(const std::string& text, const std::string& name) {
  ScenarioDocument d;
  d.file_ = name;
  try {
    d.doc_ = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << name << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
    throw ScenarioError(s.str());
  }
  return d;
}

void ScenarioDocument::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set '" + assignment + "': expected section.key=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ps(path);
  for (std::string p; std::getline(ps, p, '.');) parts.push_back(p);
  if (parts.size() < 2) {
    throw ScenarioError("--set '" + assignment + "': key must be section.key");
  }
  toml::table* t = &doc_;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    toml::node* n = t->get(parts[k]);
    if (n == nullptr) {
      t->insert_or_assign(parts[k], toml::table{});
      n = t->get(parts[k]);
    }
    if (!n->is_table())
      throw ScenarioError("--set '" + assignment + "': " + parts[k] + " is not a table");
    t = n->as_table();
  }
  // A TOML value if it parses as one (numbers, booleans, quoted strings, arrays),
  // else the raw text as a string so `--set tyre.model=beam` works unquoted.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", text);
  }
  toml::node* v = parsed.get("v");
  // Values from --set carry no source line; errors report them as "(--set)".
  t->insert_or_assign(parts.back(), *v);
}

SectionReader ScenarioDocument::section(const std::string& name) {
  const toml::node* n = doc_.get(name);
  const toml::table* tbl = nullptr;
  if (n != nullptr) {
    tbl = n->as_table();
    if (tbl == nullptr) {
      std::ostringstream s;
      s << file_ << ":" << n->source().begin.line << ": '" << name << "' must be a section";
      throw ScenarioError(s.str());
    }
  }
  resolved_.insert_or_assign(name, toml::table{});
  return SectionReader(tbl, name, file_, resolved_.get(name)->as_table());
}

std::string ScenarioDocument::key_label(const std::string& section, const std::string& key) const {
  const toml::node* n = doc_.get(section);
  return SectionReader(n ? n->as_table() : nullptr, section, file_, nullptr).key_label(key);
}

void ScenarioDocument::finish(const std::set<std::string>& known_sections) const {
  for (const auto& [k, node] : doc_) {
    const std::string key(k.str());
    // A section some reader asked for (e.g. [friction] through a tyre) is known too.
    if (known_sections.count(key) == 0 && !resolved_.contains(key)) {
      std::ostringstream s;
      // A section only an override made has no source line: tag it as SectionReader
      // tags override values, so the message does not blame the file.
      s << file_;
      if (node.source().begin.line > 0) {
        s << ":" << node.source().begin.line;
      } else {
        s << " (--set)";
      }
      s << ": unknown section or key '" << key << "'";
      throw ScenarioError(s.str());
    }
  }
}

}  // namespace bt::engine

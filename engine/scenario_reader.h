// Validated reading of TOML scenario sections. Every getter records the value it
// resolved (the default when the key is absent) so the full resolved scenario can be
// written to run.json; finish() rejects keys nobody asked for. Errors name the file,
// the line and the dotted key.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace bt::engine {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numeric interval, the one rule a key's value must satisfy: the reader checks it
// and its error message prints it ("[0, 90)", "(0, inf)"), so check and message cannot
// disagree. Infinite ends are always open.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // true: value must be > lo instead of >= lo
  bool hi_open = false;  // true: value must be < hi instead of <= hi
  static constexpr double inf = std::numeric_limits<double>::infinity();
  static Range positive() { return {0.0, inf, true, true}; }
  static Range non_negative() { return {0.0, inf, false, true}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  // [a, b)
  static Range closed_open(double a, double b) { return {a, b, false, true}; }
  // (a, b)
  static Range open(double a, double b) { return {a, b, true, true}; }
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // Interval notation, e.g. "[0, 90)", "(0, inf)".
  std::string text() const;
};

class SectionReader {
 public:
  // tbl may be null (section absent: every key takes its default). `resolved` is the
  // table that collects resolved values for this section (owned by the caller).
  SectionReader(const toml::table* tbl, std::string path, std::string file, toml::table* resolved);

  double number(const std::string& key, double def, Range range = {});
  double required_number(const std::string& key, Range range = {});
  std::optional<double> optional_number(const std::string& key, Range range = {});
  long long integer(const std::string& key, long long def, long long lo, long long hi);
  bool boolean(const std::string& key, bool def);
  // choices empty: any string.
  std::string string(const std::string& key, const std::string& def,
                     const std::vector<std::string>& choices = {});
  std::optional<std::string> optional_string(const std::string& key);
  // A fixed-size numeric array, e.g. a vector [x, y, z].
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def,
                              std::size_t size);
  // A numeric array of any length of at least min_size (finite values); empty if absent.
  std::vector<double> number_list(const std::string& key, std::size_t min_size);
  // A sub-table, e.g. [tyre.beam]; a missing one reads as empty.
  SectionReader section(const std::string& key);
  // An array of tables, e.g. [[ground.shape]]; each element gets its own reader.
  std::vector<SectionReader> table_array(const std::string& key);

  bool has(const std::string& key) const;
  // The dotted key and where its value came from, for messages naming several keys:
  // "tyre.n_circ (pull.toml:12)", "tyre.n_lat (--set)" or "tyre.n_lat (default)".
  std::string key_label(const std::string& key) const;
  // Throws for every key present in the file that no getter asked for.
  void finish() const;

  // Error helpers for checks that span several keys.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  [[noreturn]] void fail_section(const std::string& what) const;

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

 private:
  const toml::node* lookup(const std::string& key);
  std::string where(const toml::node* n) const;
  void check_range(const std::string& key, const toml::node* n, double v, const Range& r) const;

  const toml::table* tbl_;
  std::string path_;
  std::string file_;
  toml::table* resolved_;
  std::set<std::string> used_;
};

// A whole scenario document: parsed file (or built-in text) plus the resolved tree.
class ScenarioDocument {
 public:
  // Parses a file; throws ScenarioError with file and line for syntax errors or a
  // missing file.
  static ScenarioDocument from_file(const std::string& path);
  // Parses text (built-in scenarios); `name` stands in for the file name in errors.
  static ScenarioDocument from_string(const std::string& text, const std::string& name);

  // Applies `section.key=value` overrides (value parsed as a TOML value).
  void apply_override(const std::string& assignment);

  SectionReader section(const std::string& name);
  // SectionReader::key_label of a key in a top-level section, without reading it (the
  // section's resolved values stay as they are).
  std::string key_label(const std::string& section, const std::string& key) const;
  // Throws for unknown top-level sections: those neither in known_sections nor read
  // through section().
  void finish(const std::set<std::string>& known_sections) const;

  // True if the document has a top-level section or key of that name.
  bool has_section(const std::string& name) const { return doc_.contains(name); }
  const toml::table& resolved() const { return resolved_; }
  const std::string& file() const { return file_; }

 private:
  toml::table doc_;
  toml::table resolved_;
  std::string file_;
};

}  // namespace bt::engine

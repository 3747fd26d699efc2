// Output writers. Each file is streamed under "<name>.partial" and renamed to its final
// name only when the run completed, so a file with the final name is always whole.
#pragma once

#include <cstdio>
#include <string>

#include <toml++/toml.h>

#include "engine/simulation.h"

namespace bt::engine {

class PartialFile {
 public:
  // Opens "<path>.partial" for writing; throws std::runtime_error naming the path.
  explicit PartialFile(std::string path);
  ~PartialFile();  // an uncommitted file stays as .partial
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;

  std::FILE* get() { return f_; }
  void write(const std::string& s) { write(s.data(), s.size()); }
  void write(const void* data, std::size_t bytes);
  // Flushes, closes and renames to the final path; throws on I/O errors.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, partial_;
  std::FILE* f_ = nullptr;
};

// OUT/hub.csv: one row per output step.
class HubCsvWriter {
 public:
  explicit HubCsvWriter(const std::string& path);
  void row(const Simulation& sim);
  void commit() { file_.commit(); }
  static const char* header();

 private:
  PartialFile file_;
};

// OUT/elements.csv: the tyre's per-element rows (TyreModel::element_rows()).
class ElementsCsvWriter {
 public:
  ElementsCsvWriter(const std::string& path, const ElementRows& rows, bool contact_only);
  void rows(long step, double t_s);
  void commit() { file_.commit(); }

 private:
  PartialFile file_;
  const ElementRows& rows_;
  bool contact_only_;
  std::string buf_;  // reused: grows to the largest step once
};

// Writes a TOML table as a whole file (run.json as JSON, the resolved scenario as
// TOML; see tree_format.h), via a .partial file.
void write_json_file(const std::string& path, const toml::table& t);
void write_toml_file(const std::string& path, const toml::table& t);

}  // namespace bt::engine

#include "engine/python/errors.h"

#include <regex>
#include <stdexcept>

#include "engine/python/bindings.h"
#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "magicformula/mf_tir_reader.h"

namespace bt::python {
namespace {

// The exception types, created once by bind_errors() (module lifetime: never freed).
PyObject* g_scenario_error = nullptr;
PyObject* g_tyre_file_error = nullptr;
PyObject* g_run_error = nullptr;

std::optional<std::string> group(const std::smatch& m, std::size_t k) {
  if (k >= m.size() || !m[k].matched) return std::nullopt;
  return m[k].str();
}

py::object opt(const std::optional<std::string>& s) {
  return s ? py::object(py::str(*s)) : py::object(py::none());
}
py::object opt(const std::optional<long>& v) {
  return v ? py::object(py::int_(*v)) : py::object(py::none());
}

// Sets the Python error: an instance of `type` with the message and its place.
void set_error(PyObject* type, const std::string& message, const ErrorPlace& at,
               py::object summary = py::none()) {
  py::object exc = py::reinterpret_borrow<py::object>(type)(message);
  exc.attr("file") = opt(at.file);
  exc.attr("line") = opt(at.line);
  exc.attr("key") = opt(at.key);
  if (!summary.is_none()) exc.attr("summary") = summary;
  PyErr_SetObject(type, exc.ptr());
}

PyObject* new_exception(py::module_& m, const char* name, const char* doc, PyObject* base) {
  const std::string full = std::string("beamtire.") + name;
  PyObject* t = PyErr_NewExceptionWithDoc(full.c_str(), doc, base, nullptr);
  if (t == nullptr) throw py::error_already_set();
  m.add_object(name, py::reinterpret_borrow<py::object>(t));
  return t;
}

// The unkeyed forms: "FILE:LINE: ..." or "FILE: ...".
void place_of_unkeyed(const std::string& message, ErrorPlace& at) {
  std::smatch m;
  static const std::regex file_line(R"(^(.*?):(\d+): )");
  static const std::regex file_only(R"(^(.*?): )");
  if (std::regex_search(message, m, file_line)) {
    at.file = group(m, 1);
    at.line = std::stol(m[2].str());
  } else if (std::regex_search(message, m, file_only)) {
    at.file = group(m, 1);
  }
}

}  // namespace

ErrorPlace scenario_error_place(const std::string& message) {
  ErrorPlace at;
  std::smatch m;
  // "FILE[:LINE| (--set)]: key 'K'..." and the other forms of SectionReader and
  // ScenarioDocument. The file is the shortest prefix for which the rest matches.
  static const std::regex keyed(
      R"(^(.*?)(?::(\d+)| \(--set\))?: (?:key '([^']+)'|unknown key '([^']+)'|)"
      R"(unknown section or key '([^']+)'|section \[([^\]]+)\]|'([^']+)' must be a section))");
  static const std::regex set_option(R"(^--set '([^'=]*)=?)");
  if (std::regex_search(message, m, keyed)) {
    at.file = group(m, 1);
    if (auto l = group(m, 2)) at.line = std::stol(*l);
    for (std::size_t k = 3; k <= 7 && !at.key; ++k) at.key = group(m, k);
  } else if (std::regex_search(message, m, set_option)) {
    at.key = group(m, 1);  // a malformed override: no file, the key as given
  } else {
    place_of_unkeyed(message, at);
  }
  return at;
}

ErrorPlace tyre_file_error_place(const std::string& message) {
  ErrorPlace at;
  std::smatch m;
  static const std::regex keyed(R"(^(.*?):(\d+): (\[[A-Za-z0-9_]+\] )?([A-Za-z][A-Za-z0-9_]*): )");
  if (std::regex_search(message, m, keyed)) {
    at.file = group(m, 1);
    at.line = std::stol(m[2].str());
    at.key = m[4].str();
  } else {
    place_of_unkeyed(message, at);
  }
  return at;
}

void raise_scenario_error(const std::string& message) {
  set_error(g_scenario_error, message, scenario_error_place(message));
  throw py::error_already_set();
}

void raise_run_error(const std::string& message, py::object summary) {
  set_error(g_run_error, message, {}, std::move(summary));
  throw py::error_already_set();
}

void bind_errors(py::module_& m) {
  g_scenario_error = new_exception(
      m, "ScenarioError",
      "Bad scenario input (the program's exit status 2). The message is the program's;\n"
      "attributes: file (str or None), line (int or None: 1-based line in file),\n"
      "key (dotted key such as 'rig.mass_kg', or the section name, or None).",
      PyExc_ValueError);
  g_tyre_file_error = new_exception(
      m, "TyreFileError",
      "Bad tyre property file (.tir, .tire). Attributes: file, line, key (the .tir key).",
      PyExc_ValueError);
  g_run_error = new_exception(
      m, "RunError",
      "A run that could not go on (the program's exit status 1): non-finite state,\n"
      "Newton failure, a load beyond the model. The message says what, where and when.\n"
      "From beamtire.run(), attribute summary holds run.json as a dict.",
      PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::ScenarioError& e) {
      set_error(g_scenario_error, e.what(), scenario_error_place(e.what()));
    } catch (const mf::TirError& e) {
      set_error(g_tyre_file_error, e.what(), tyre_file_error_place(e.what()));
    } catch (const engine::RunError& e) {
      set_error(g_run_error, e.what(), {});
    }
  });
}

}  // namespace bt::python

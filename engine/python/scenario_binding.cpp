// beamtire.Scenario and beamtire.run().
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "engine/default_scenario.h"
#include "engine/python/bindings.h"
#include "engine/python/errors.h"
#include "engine/python/scenario_handle.h"
#include "engine/run.h"
#include "engine/simulation.h"
#include "engine/tree_format.h"

namespace bt::python {
namespace {

namespace fs = std::filesystem;

std::string quoted_toml_string(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      q += buf;
    } else {
      q += c;
    }
  }
  return q + "\"";
}

ScenarioHandle load(const fs::path& path, const py::object& overrides) {
  ScenarioHandle s = ScenarioHandle::from_file(path.string());
  if (!overrides.is_none()) s.apply(overrides.cast<py::dict>());
  s.check();
  return s;
}

ScenarioHandle from_toml(const std::string& text, const py::object& overrides,
                         const std::string& name, const fs::path& scenario_dir) {
  ScenarioHandle s{text, name, scenario_dir.string(), name, {}};
  if (!overrides.is_none()) s.apply(overrides.cast<py::dict>());
  s.check();
  return s;
}

std::string resolved_toml(const ScenarioHandle& s) {
  engine::ScenarioDocument doc = s.document();
  engine::SimulationOptions so;
  so.scenario_dir = s.scenario_dir;
  so.check_only = true;
  const engine::Simulation sim(doc, so);
  std::ostringstream out;
  engine::write_toml(out, doc.resolved());
  return out.str();
}

// `beamtire run`: outputs in OUT, the summary printed on sys.stdout, run.json returned.
py::dict run(const ScenarioHandle& s, const py::object& out, int threads, bool progress) {
  engine::RunOptions opt;
  opt.out_dir = out.is_none() ? std::string() : py::str(out).cast<std::string>();
  opt.scenario_label = s.label;
  opt.scenario_dir = s.scenario_dir;
  opt.threads = threads_or_default(threads);
  opt.progress = progress;
  engine::ScenarioDocument doc = s.document();
  std::ostringstream text, err;
  engine::RunResult res;
  {
    py::gil_scoped_release nogil;
    res = engine::run_scenario(doc, opt, text, err);
  }
  py::print(text.str(), py::arg("end") = "", py::arg("flush") = true);
  if (res.exit_code == 2) raise_scenario_error(res.error);
  const fs::path json = fs::path(res.out_dir) / engine::kRunJson;
  py::object summary = py::none();
  if (fs::exists(json)) {
    py::object f = py::module_::import("builtins").attr("open")(json.string());
    summary = py::module_::import("json").attr("load")(f);
    f.attr("close")();
  }
  if (res.exit_code != 0) raise_run_error(res.error, summary);
  return summary.cast<py::dict>();
}

}  // namespace

std::string toml_value_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return py::repr(v).cast<std::string>();  // shortest round-trip digits
  }
  if (py::isinstance<py::str>(v)) return quoted_toml_string(v.cast<std::string>());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string t = "[";
    for (const py::handle item : v) {
      if (t.size() > 1) t += ", ";
      t += toml_value_text(item);
    }
    return t + "]";
  }
  // NumPy scalars and other numbers: through float.
  if (py::hasattr(v, "__float__"))
    return toml_value_text(py::float_(py::reinterpret_borrow<py::object>(v)));
  throw py::type_error("set: cannot write a " +
                       py::str(v.get_type().attr("__name__")).cast<std::string>() +
                       " as a TOML value (use bool, int, float, str or a list of them)");
}

ScenarioHandle scenario_of(const py::object& scenario, const py::object& set) {
  ScenarioHandle s;
  if (py::isinstance<ScenarioHandle>(scenario)) {
    s = scenario.cast<ScenarioHandle>();
  } else if (py::isinstance<py::str>(scenario) || py::hasattr(scenario, "__fspath__")) {
    const py::object path = py::module_::import("os").attr("fspath")(scenario);
    s = ScenarioHandle::from_file(path.cast<std::string>());
  } else {
    throw py::type_error(
        "scenario: expected a beamtire.Scenario or a path (str or os.PathLike), got " +
        py::str(scenario.get_type().attr("__name__")).cast<std::string>());
  }
  if (!set.is_none()) s.apply(set.cast<py::dict>());
  return s;
}

ScenarioHandle ScenarioHandle::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) engine::ScenarioDocument::from_file(path);  // throws the program's message
  std::stringstream buf;
  buf << in.rdbuf();
  return {buf.str(), path, fs::path(path).parent_path().string(), path, {}};
}

engine::ScenarioDocument ScenarioHandle::document() const {
  engine::ScenarioDocument d = engine::ScenarioDocument::from_string(text, name);
  for (const std::string& o : overrides) d.apply_override(o);
  return d;
}

void ScenarioHandle::apply(const py::dict& more) {
  std::vector<std::string> all = overrides;
  for (const auto& [k, v] : more) {
    all.push_back(py::str(k).cast<std::string>() + "=" + toml_value_text(v));
  }
  engine::ScenarioDocument d = engine::ScenarioDocument::from_string(text, name);
  for (const std::string& o : all) d.apply_override(o);  // malformed ones throw here
  overrides = std::move(all);
}

void ScenarioHandle::check() const {
  engine::ScenarioDocument copy = document();
  engine::SimulationOptions so;
  so.scenario_dir = scenario_dir;
  so.check_only = true;
  try {
    const engine::Simulation sim(copy, so);
  } catch (const engine::ScenarioError&) {
    throw;
  } catch (const std::exception& e) {
    // As `beamtire run`: failures while building that are not reader errors (an
    // unreadable mesh) are bad input too.
    raise_scenario_error(std::string("while setting up the run: ") + e.what());
  }
}

void bind_scenario(py::module_& m) {
  py::class_<ScenarioHandle>(m, "Scenario",
                             "A scenario (TOML) read and checked as `beamtire run` does.\n"
                             "Keys, sections and units: docs/scenario-reference.md.")
      .def_static(
          "load", [](const fs::path& path, const py::object& set) { return load(path, set); },
          py::arg("path"), py::kw_only(), py::arg("set") = py::none(),
          "Reads a scenario file. set: {'section.key': value} overrides, as\n"
          "`--set section.key=value` (values: bool, int, float, str or lists). Every\n"
          "section is validated now; bad input raises ScenarioError (file, line, key).\n"
          "Relative paths inside the file are read from the file's folder.")
      .def_static(
          "from_toml",
          [](const std::string& text, const py::object& set, const std::string& name,
             const fs::path& dir) { return from_toml(text, set, name, dir); },
          py::arg("text"), py::kw_only(), py::arg("set") = py::none(), py::arg("name") = "<string>",
          py::arg("scenario_dir") = "",
          "Parses scenario text. name stands for the file name in error messages;\n"
          "relative paths inside are read from scenario_dir (default: working directory).")
      .def_static(
          "default",
          [](const py::object& set) {
            return from_toml(engine::default_scenario_text(), set,
                             "<built-in " + engine::default_scenario_name() + ">", "");
          },
          py::kw_only(), py::arg("set") = py::none(),
          "The built-in default scenario (what `beamtire run` runs without a file).")
      .def(
          "set",
          [](ScenarioHandle& s, const std::string& key, const py::object& value) {
            py::dict d;
            d[py::str(key)] = value;
            ScenarioHandle next = s;  // unchanged when the new value is rejected
            next.apply(d);
            next.check();
            s = std::move(next);
          },
          py::arg("key"), py::arg("value"),
          "Overrides one key ('section.key' or 'section.sub.key') and re-validates.")
      .def("resolved_toml", &resolved_toml,
           "The resolved scenario as TOML text: every key with the value a run would use\n"
           "(as `beamtire run --print-scenario`).")
      .def_property_readonly(
          "file", [](const ScenarioHandle& s) { return s.name; },
          "The file name (or name given to from_toml) used in messages.")
      .def_property_readonly(
          "scenario_dir", [](const ScenarioHandle& s) { return s.scenario_dir; },
          "Folder relative paths inside the scenario are read from.")
      .def("__repr__",
           [](const ScenarioHandle& s) { return "<beamtire.Scenario " + s.name + ">"; });

  m.def(
      "run",
      [](const py::object& scenario, const py::object& out, const py::object& set, int threads,
         bool progress) { return run(scenario_of(scenario, set), out, threads, progress); },
      py::arg("scenario"), py::kw_only(), py::arg("out") = py::none(), py::arg("set") = py::none(),
      py::arg("threads") = 0, py::arg("progress") = false,
      "What `beamtire run SCENARIO --out OUT --set k=v` does: runs the scenario (a path or\n"
      "a Scenario) and writes OUT/hub.csv, OUT/run.json, OUT/scenario.toml and the\n"
      "outputs [output] asks for (OUT defaults to [output] dir). Prints the program's\n"
      "summary and returns run.json as a dict (steps, simulated_time_s, wall_time_s,\n"
      "peaks, final, timings_s, ...). threads: OpenMP threads, 0 = all cores, 1 to 1024\n"
      "explicit (anything else raises ValueError).\n"
      "Bad input raises ScenarioError; a failed run raises RunError (with .summary).");
}

}  // namespace bt::python

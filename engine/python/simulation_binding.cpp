// beamtire.Simulation: a run stepped from Python. The state of the current step is read
// straight from the engine: sim.hub (the hub.csv row) and sim.elements() (the
// elements.csv columns as NumPy arrays, filled in place from the tyre).
#include <atomic>
#include <chrono>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "engine/outputs.h"
#include "engine/progress.h"
#include "engine/python/bindings.h"
#include "engine/python/errors.h"
#include "engine/python/scenario_handle.h"
#include "engine/simulation.h"
#include "engine/tyre_beam.h"

namespace bt::python {
namespace {

// hub.csv columns in the file's order (engine/outputs.cpp, HubCsvWriter).
std::vector<std::string> hub_columns() {
  std::vector<std::string> cols;
  std::stringstream s(engine::HubCsvWriter::header());
  for (std::string c; std::getline(s, c, ',');) {
    if (!c.empty() && c.back() == '\n') c.pop_back();
    cols.push_back(c);
  }
  return cols;
}

class SimulationHandle {
 public:
  SimulationHandle(const ScenarioHandle& s, int threads) : doc_(s.document()) {
    engine::SimulationOptions so;
    so.threads = threads_or_default(threads);  // before any model is built
    so.scenario_dir = s.scenario_dir;
    try {
      sim_ = std::make_unique<engine::Simulation>(doc_, so);
      steps_taken_.store(sim_->step_index());
    } catch (const engine::ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      raise_scenario_error(std::string("while setting up the run: ") + e.what());
    }
  }

  // One step; RunError when the run cannot go on (as exit status 1 of the program).
  void step() {
    std::string error;
    {
      py::gil_scoped_release nogil;
      error = guarded_step();
    }
    if (!error.empty()) raise_run_error(error);
  }

  // Steps until t >= until_s (within a millionth of a step) or the end of the run.
  // The GIL is released while stepping; Ctrl-C is honoured between chunks of steps.
  long run(const py::object& until_s, bool progress) {
    const double dt = sim_->scenario().dt_s;
    const double until = until_s.is_none() ? sim_->scenario().duration_s : until_s.cast<double>();
    const long start = sim_->step_index();
    engine::ProgressBar bar(progress, sim_->total_steps(), sim_->scenario().duration_s);
    auto more = [&]() { return !sim_->done() && sim_->t() < until - 1e-6 * dt; };
    while (more()) {
      std::string error;
      {
        py::gil_scoped_release nogil;
        const auto chunk_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
        while (error.empty() && more() && std::chrono::steady_clock::now() < chunk_end) {
          error = guarded_step();
          bar.update(sim_->step_index(), sim_->t());
        }
      }
      if (!error.empty()) {
        bar.finish();
        raise_run_error(error);
      }
      if (PyErr_CheckSignals() != 0) {
        bar.finish();
        throw py::error_already_set();
      }
    }
    bar.finish();
    return sim_->step_index() - start;
  }

  py::dict hub() const {
    static const std::vector<std::string> cols = hub_columns();
    const engine::RimState& r = sim_->rim();
    const engine::TyreOutput& o = sim_->tyre_output();
    const double v[] = {sim_->t(),        r.p_W.x(), r.p_W.y(), r.p_W.z(),        r.phi_rad,
                        r.v_W.x(),        r.v_W.y(), r.v_W.z(), r.omega_radps,    o.slip,
                        o.slip_angle_rad, o.F_H.x(), o.F_H.y(), o.F_H.z(),        o.M_H.x(),
                        o.M_H.y(),        o.M_H.z(), o.F_W.x(), o.F_W.y(),        o.F_W.z(),
                        o.M_W.x(),        o.M_W.y(), o.M_W.z(), o.loaded_radius_m};
    constexpr std::size_t kFloats = sizeof v / sizeof v[0];
    if (cols.size() != kFloats + 4) throw std::logic_error("hub.csv columns changed");
    py::dict d;
    d[py::str(cols[0])] = sim_->step_index();
    for (std::size_t k = 0; k < kFloats; ++k) d[py::str(cols[k + 1])] = v[k];
    d[py::str(cols[kFloats + 1])] = o.in_contact ? 1 : 0;
    d[py::str(cols[kFloats + 2])] = sim_->last_report().iterations;
    d[py::str(cols[kFloats + 3])] = o.sinkage_m;
    return d;
  }

  py::dict elements(bool contact_only) const;
  std::vector<std::string> element_columns() const;

  const engine::Simulation& sim() const { return *sim_; }
  // Steps taken, readable from another Python thread while run() steps without the GIL
  // (the Simulation itself is not to be read then).
  long steps_taken() const { return steps_taken_.load(std::memory_order_relaxed); }

 private:
  std::string guarded_step() {
    try {
      sim_->step();
      steps_taken_.store(sim_->step_index(), std::memory_order_relaxed);
    } catch (const std::exception& e) {
      return e.what();
    }
    return {};
  }
  const engine::BeamTyreModel& beam_tyre() const {
    const auto* b = dynamic_cast<const engine::BeamTyreModel*>(&sim_->tyre());
    if (b == nullptr) {
      throw py::value_error("elements(): the \"" + sim_->tyre().name() +
                            "\" tyre has no per-element results (only the beam tyre has)");
    }
    return *b;
  }

  engine::ScenarioDocument doc_;  // the simulation's own copy (it records resolved keys)
  std::unique_ptr<engine::Simulation> sim_;
  std::atomic<long> steps_taken_{0};
};

// Column names of elements.csv after step and t_s (beamtire/element_csv.h).
std::vector<std::string> SimulationHandle::element_columns() const {
  std::vector<std::string> cols;
  std::stringstream s(beam_tyre().csv_header());
  for (std::string c; std::getline(s, c, ',');) cols.push_back(c);
  cols.erase(cols.begin(), cols.begin() + 2);  // step, t_s: scalars of the step
  return cols;
}

// One array per column, each written once from the tyre's element results (no
// intermediate copy): i, j int32; in_contact bool; the rest float64 in the units of
// the column name.
py::dict SimulationHandle::elements(bool contact_only) const {
  const beamtire::BeamTyre& tyre = beam_tyre().tyre();
  const std::vector<std::string> cols = element_columns();
  const bool soil = tyre.soil() != nullptr;
  constexpr std::size_t kValues = 16;  // x_m .. pressure_Pa
  if (cols.size() != 2 + kValues + 1 + (soil ? 2 : 0)) {
    throw std::logic_error("elements.csv columns changed: update engine/python");
  }
  std::vector<int> ids;
  if (contact_only) {
    ids = tyre.contact_elements();
  } else {
    ids.resize(static_cast<std::size_t>(tyre.size()));
    for (int e = 0; e < tyre.size(); ++e) ids[static_cast<std::size_t>(e)] = e;
  }
  const auto n = static_cast<py::ssize_t>(ids.size());
  py::array_t<std::int32_t> i_col(n), j_col(n);
  py::array_t<bool> contact_col(n);
  const std::size_t n_float = kValues + (soil ? 2 : 0);
  std::vector<py::array_t<double>> f;
  std::vector<double*> out;
  for (std::size_t k = 0; k < n_float; ++k) {
    f.emplace_back(n);
    out.push_back(f.back().mutable_data());
  }
  {
    auto ic = i_col.mutable_unchecked<1>();
    auto jc = j_col.mutable_unchecked<1>();
    auto cc = contact_col.mutable_unchecked<1>();
    const int nl = tyre.n_lat();
    beamtire::BeamTyre::ElementOut o;
    for (py::ssize_t r = 0; r < n; ++r) {
      const int e = ids[static_cast<std::size_t>(r)];
      tyre.element_out(e, o);
      ic(r) = e / nl;
      jc(r) = e % nl;
      const double v[kValues + 2] = {
          o.tip_W.x(), o.tip_W.y(), o.tip_W.z(), o.u[0],        o.u[1],      o.u[2],
          o.F[0],      o.F[1],      o.F[2],      o.F_W.x(),     o.F_W.y(),   o.F_W.z(),
          o.p_W.x(),   o.p_W.y(),   o.p_W.z(),   o.pressure_Pa, o.sinkage_m, o.shear_disp_m};
      for (std::size_t k = 0; k < n_float; ++k) out[k][r] = v[k];
      cc(r) = o.contact;
    }
  }
  py::dict d;
  d[py::str(cols[0])] = i_col;
  d[py::str(cols[1])] = j_col;
  for (std::size_t k = 0; k < kValues; ++k) d[py::str(cols[2 + k])] = f[k];
  d[py::str(cols[2 + kValues])] = contact_col;
  if (soil) {
    d[py::str(cols[3 + kValues])] = f[kValues];
    d[py::str(cols[4 + kValues])] = f[kValues + 1];
  }
  return d;
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<SimulationHandle>(
      m, "Simulation",
      "One run of a scenario, stepped from Python (the engine's Simulation). Nothing is\n"
      "written to disk: read the state with t, hub and elements() after each step.")
      .def(py::init([](const py::object& scenario, const py::object& set, int threads) {
             return std::make_unique<SimulationHandle>(scenario_of(scenario, set), threads);
           }),
           py::arg("scenario"), py::kw_only(), py::arg("set") = py::none(), py::arg("threads") = 1,
           "Builds the models and the initial state (settling when [rig] settle = true).\n"
           "scenario: a Scenario or a path (str or os.PathLike), read as Scenario.load\n"
           "reads it. set: {'section.key': value} overrides applied on top (as --set).\n"
           "threads: OpenMP threads of the tyre (0 = all cores, 1 to 1024; anything else\n"
           "raises ValueError). Bad input raises ScenarioError.")
      .def("step", &SimulationHandle::step,
           "Advances one step of dt_s (GIL released). RunError when the run cannot go on;\n"
           "does nothing at the end of the run.")
      .def("run", &SimulationHandle::run, py::kw_only(), py::arg("until_s") = py::none(),
           py::arg("progress") = false,
           "Steps until t >= until_s (s; default: the scenario's duration_s) or the end.\n"
           "The GIL is released while stepping; Ctrl-C stops between chunks of steps.\n"
           "progress: the program's progress bar on stderr. Returns the steps taken.")
      .def_property_readonly(
          "t", [](const SimulationHandle& s) { return s.sim().t(); },
          "(s) simulated time of the current step")
      .def_property_readonly(
          "step_index", [](const SimulationHandle& s) { return s.steps_taken(); },
          "steps taken so far (hub.csv column step); may be read from another thread\n"
          "while run() steps")
      .def_property_readonly(
          "total_steps", [](const SimulationHandle& s) { return s.sim().total_steps(); },
          "steps of the whole run (duration_s / dt_s)")
      .def_property_readonly(
          "dt_s", [](const SimulationHandle& s) { return s.sim().scenario().dt_s; },
          "(s) step size")
      .def_property_readonly(
          "duration_s", [](const SimulationHandle& s) { return s.sim().scenario().duration_s; },
          "(s) simulated time of the whole run")
      .def_property_readonly(
          "done", [](const SimulationHandle& s) { return s.sim().done(); },
          "True after the last step")
      .def_property_readonly(
          "tyre", [](const SimulationHandle& s) { return s.sim().tyre().name(); },
          "the tyre model: 'beam', 'mf' or 'spring'")
      .def_property_readonly(
          "ground", [](const SimulationHandle& s) { return s.sim().ground_description(); },
          "the ground, as run.json describes it")
      .def_property_readonly(
          "initial_height_m", [](const SimulationHandle& s) { return s.sim().initial_height_m(); },
          "(m) hub height at t = 0 (after settling when [rig] settle = true)")
      .def_property_readonly(
          "hub", &SimulationHandle::hub,
          "The hub.csv row of the current step as a dict, keyed by the hub.csv columns\n"
          "(units in the names; forces Fx_N.. in TYDEX W at the contact point, Fx_world_N.. in\n"
          "world axes at the hub centre): step, t_s, x_m, ..., contact, newton_iterations,\n"
          "sinkage_m. docs/outputs.md describes each column.")
      .def_property_readonly_static(
          "hub_columns", [](const py::object&) { return hub_columns(); },
          "the keys of hub, in hub.csv order")
      .def("elements", &SimulationHandle::elements, py::kw_only(), py::arg("contact_only") = false,
           "The elements.csv columns of the current step (beam tyre) as a dict of NumPy\n"
           "arrays, one entry per element (e = i n_lat + j) or per contact element:\n"
           "i, j (int32), x_m..z_m (deformed tip, world), u_theta_m, u_z_m, u_r_m,\n"
           "F_theta_N, F_z_N, F_r_N, Fx_world_N..Fz_world_N, px_world_m..pz_world_m, pressure_Pa,\n"
           "in_contact (bool); on soil also sinkage_m, shear_disp_m. Fresh arrays each\n"
           "call, written once from the tyre's state.")
      .def_property_readonly("element_columns", &SimulationHandle::element_columns,
                             "the keys of elements(), in elements.csv order")
      .def_property_readonly(
          "counters",
          [](const SimulationHandle& s) {
            const engine::SimulationCounters c = s.sim().counters();
            py::dict d;
            d["newton_iterations"] = c.newton_iterations;
            d["newton_iterations_max"] = c.newton_iterations_max;
            d["finite_difference_steps"] = c.fd_jacobian_steps;
            d["not_converged_steps"] = c.newton_failures;
            d["tyre_evaluations"] = c.tyre_evaluations;
            d["tyre_jacobians"] = c.tyre_jacobians;
            return d;
          },
          "Newton and tyre-evaluation counts so far (run.json newton)");
}

}  // namespace bt::python

#include "engine/run.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/interrupt.h"
#include "engine/outputs.h"
#include "engine/progress.h"
#include "engine/simulation.h"
#include "engine/vtk_series.h"
#include "terrain/raster_io.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Removes the outputs of an earlier run in the same directory, so no stale file can be
// mistaken for this run's result.
void remove_stale(const fs::path& dir) {
  for (const char* name :
       {kHubCsv, kElementsCsv, kRunJson, kResolvedToml, kSoilFinalAsc, kSoilFinalTif}) {
    std::error_code ec;
    fs::remove(dir / name, ec);
    fs::remove(dir / (std::string(name) + ".partial"), ec);
  }
  remove_stale_vtk(dir.string());
}

// "1.2 MB" style sizes for the summary.
std::string human_bytes(double b) {
  std::ostringstream s;
  s << std::setprecision(3);
  if (b < 1e3)
    s << b << " B";
  else if (b < 1e6)
    s << b / 1e3 << " kB";
  else if (b < 1e9)
    s << b / 1e6 << " MB";
  else
    s << b / 1e9 << " GB";
  return s.str();
}

void track_peaks(RunPeaks& p, const TyreOutput& o) {
  p.Fz_max_N = std::max(p.Fz_max_N, o.F_H.z());
  p.Fx_absmax_N = std::max(p.Fx_absmax_N, std::abs(o.F_H.x()));
  p.Fy_absmax_N = std::max(p.Fy_absmax_N, std::abs(o.F_H.y()));
  p.Mz_absmax_Nm = std::max(p.Mz_absmax_Nm, std::abs(o.M_H.z()));
  p.sinkage_max_m = std::max(p.sinkage_max_m, o.sinkage_m);
}

struct RunRecord {
  const ScenarioDocument* doc = nullptr;
  const RunOptions* opt = nullptr;
  const Simulation* sim = nullptr;
  RunResult* res = nullptr;
  std::string started_utc;
  Clock::time_point t0;
  double output_s = 0.0;
  double wall() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  toml::array outputs;
  // What was written, in order: file (relative to OUT) and its size; a folder of files
  // (vtk/) with their count.
  struct Written {
    std::string name;
    std::uintmax_t bytes = 0;
    long files = 1;
  };
  std::vector<Written> written;
  void add(const fs::path& dir, const std::string& name) {
    std::error_code ec;
    const std::uintmax_t b = fs::file_size(dir / name, ec);
    written.push_back({name, ec ? 0 : b, 1});
    outputs.push_back(name);
  }
};

// run.json's sections, one function each; toml tables keep their keys sorted, so the
// file does not depend on the order they are listed in.
toml::table timings_table(const Simulation& s, const RunRecord& r) {
  const StageTimes st = s.times();
  return toml::table{{"setup", st.setup_s},   {"solve", st.solve_s},   {"tyre_evaluate", st.tyre_s},
                     {"commit", st.commit_s}, {"checks", st.checks_s}, {"output", r.output_s},
                     {"total", r.res->wall_s}};
}

toml::table newton_table(const Simulation& s) {
  const SimulationCounters c = s.counters();
  return toml::table{{"iterations_total", c.newton_iterations},
                     {"iterations_max_per_step", c.newton_iterations_max},
                     {"finite_difference_steps", c.fd_jacobian_steps},
                     {"not_converged_steps", c.newton_failures},
                     {"tyre_evaluations", c.tyre_evaluations},
                     {"tyre_jacobians", c.tyre_jacobians}};
}

toml::table soil_table(const Simulation& s, const terrain::SoilGrid& soil, const RunRecord& r) {
  const double touched = static_cast<double>(soil.touched_cells());
  return toml::table{
      {"touched_cells", static_cast<std::int64_t>(soil.touched_cells())},
      {"state_bytes", static_cast<std::int64_t>(soil.bytes())},
      {"bytes_per_touched_cell", touched > 0 ? static_cast<double>(soil.bytes()) / touched : 0.0},
      {"final_sinkage_m", s.tyre_output().sinkage_m},
      {"max_sinkage_m", r.res->peaks.sinkage_max_m}};
}

toml::table peaks_table(const RunPeaks& p) {
  return toml::table{{"Fz_max_N", p.Fz_max_N},
                     {"Fx_absmax_N", p.Fx_absmax_N},
                     {"Fy_absmax_N", p.Fy_absmax_N},
                     {"Mz_absmax_Nm", p.Mz_absmax_Nm}};
}

// The state at the end of a completed run (sweep summaries read it back).
toml::table final_state_table(const Simulation& s) {
  const RimState& q = s.rim();
  const TyreOutput& o = s.tyre_output();
  return toml::table{{"t_s", s.t()},
                     {"x_m", q.p_W.x()},
                     {"y_m", q.p_W.y()},
                     {"z_m", q.p_W.z()},
                     {"omega_radps", q.omega_radps},
                     {"slip", o.slip},
                     {"slip_angle_rad", o.slip_angle_rad},
                     {"Fx_N", o.F_H.x()},
                     {"Fy_N", o.F_H.y()},
                     {"Fz_N", o.F_H.z()},
                     {"Mz_Nm", o.M_H.z()}};
}

// The parts of run.json that need the built simulation.
void insert_simulation_sections(toml::table& t, const Simulation& s, const RunRecord& r) {
  t.insert("steps_planned", s.total_steps());
  t.insert("tyre", s.tyre().name());
  if (const auto defaulted = s.tyre().defaulted_coefficients(); !defaulted.empty()) {
    toml::array a;
    for (const std::string& d : defaulted) a.push_back(d);
    t.insert("tyre_defaulted_coefficients", std::move(a));
  }
  t.insert("ground", s.ground_description());
  t.insert("initial_height_m", s.initial_height_m());
  t.insert("timings_s", timings_table(s, r));
  // Where the tyre's evaluation time goes (beam tyre: rays, radial_solve, ...); the
  // rest of timings_s.tyre_evaluate is the adapter and the parts not timed.
  const auto stages = s.tyre_stage_seconds();
  if (!stages.empty()) {
    toml::table ts;
    for (const auto& [name, sec] : stages) ts.insert(name, sec);
    t.insert("tyre_stages_s", std::move(ts));
  }
  t.insert("newton", newton_table(s));
  if (const terrain::SoilGrid* soil = s.soil()) t.insert("soil", soil_table(s, *soil, r));
}

toml::table run_json(const RunRecord& r) {
  const RunResult& res = *r.res;
  toml::table t;
  t.insert("program", "beamtire");
  t.insert("version", BT_VERSION);
  t.insert("status", res.exit_code == 0                      ? "ok"
                     : res.exit_code == kInterruptedExitCode ? "interrupted"
                                                             : "failed");
  t.insert("exit_code", res.exit_code);
  if (!res.error.empty()) t.insert("error", res.error);
  t.insert("scenario_file", r.opt->scenario_label);
  t.insert("out_dir", res.out_dir);
  t.insert("started_utc", r.started_utc);
  t.insert("threads", r.opt->threads > 0 ? r.opt->threads : omp_get_max_threads());
  t.insert("steps", res.steps);
  t.insert("simulated_time_s", res.simulated_s);
  t.insert("wall_time_s", res.wall_s);
  t.insert("real_time_factor", res.wall_s > 0.0 ? res.simulated_s / res.wall_s : 0.0);
  if (r.sim != nullptr) insert_simulation_sections(t, *r.sim, r);
  t.insert("peaks", peaks_table(res.peaks));
  if (r.sim != nullptr && res.exit_code == 0) t.insert("final", final_state_table(*r.sim));
  t.insert("outputs", r.outputs);
  toml::table ob;
  for (const auto& w : r.written) ob.insert(w.name, static_cast<std::int64_t>(w.bytes));
  if (!r.written.empty()) t.insert("output_bytes", std::move(ob));
  t.insert("scenario", r.doc->resolved());
  return t;
}

// Writes run.json, ignoring a failure to write it (the run's own error is the one to report).
void try_write_run_json(const fs::path& dir, const RunRecord& rec) {
  try {
    write_json_file((dir / kRunJson).string(), run_json(rec));
  } catch (const std::exception&) {
  }
}

void print_summary(std::ostream& out, const RunResult& res, const Simulation& sim,
                   const RunOptions& opt, const RunRecord& rec) {
  const SimulationCounters c = sim.counters();
  out << std::setprecision(4);
  out << "beamtire " BT_VERSION ": " << kind_name(sim.scenario().kind) << " scenario, "
      << sim.tyre().name() << " tyre on " << sim.ground_description() << " (" << opt.scenario_label
      << ")\n";
  out << "  simulated " << res.simulated_s << " s in " << res.steps << " steps of "
      << sim.scenario().dt_s << " s; wall time " << res.wall_s << " s; real-time factor "
      << (res.wall_s > 0.0 ? res.simulated_s / res.wall_s : 0.0) << " (simulated / wall)\n";
  out << "  peak forces: Fz " << res.peaks.Fz_max_N << " N, |Fx| " << res.peaks.Fx_absmax_N
      << " N, |Fy| " << res.peaks.Fy_absmax_N << " N, |Mz| " << res.peaks.Mz_absmax_Nm << " N m\n";
  if (sim.soil()) {
    out << "  soil: peak sinkage " << res.peaks.sinkage_max_m << " m, final "
        << sim.tyre_output().sinkage_m << " m; " << sim.soil()->touched_cells()
        << " columns touched\n";
  }
  out << "  Newton: "
      << (res.steps > 0 ? static_cast<double>(c.newton_iterations) / static_cast<double>(res.steps)
                        : 0.0)
      << " iterations per step on average, at most " << c.newton_iterations_max << "\n";
  out << "  outputs in " << res.out_dir << "/:";
  for (const RunRecord::Written& w : rec.written) {
    out << (&w == &rec.written.front() ? " " : ", ") << w.name;
    if (w.files > 1) out << " (" << w.files << " files)";
    out << " " << human_bytes(static_cast<double>(w.bytes));
  }
  out << "\n";
}

// Step 1: every section read and checked before anything is written. On bad input the
// error is printed and, with an output folder given, recorded in its run.json.
std::unique_ptr<Simulation> build_simulation(ScenarioDocument& doc, const RunOptions& opt,
                                             RunRecord& rec, std::ostream& err) {
  RunResult& res = *rec.res;
  std::unique_ptr<Simulation> sim;
  try {
    SimulationOptions so;
    so.threads = opt.threads;
    so.scenario_dir = opt.scenario_dir;
    so.max_memory_gb = opt.max_memory_gb;
    so.memory_share = opt.memory_share;
    sim = std::make_unique<Simulation>(doc, so);
  } catch (const ScenarioError& e) {
    res.exit_code = 2;
    res.error = e.what();
  } catch (const std::exception& e) {
    // Failures while building that are not input errors (e.g. an unreadable mesh).
    res.exit_code = 2;
    res.error = std::string("while setting up the run: ") + e.what();
  }
  if (!sim) {
    err << "beamtire: error: " << res.error << "\n";
    if (!opt.out_dir.empty()) {
      // Leave a record of the failure where the outputs would have gone.
      res.out_dir = opt.out_dir;
      std::error_code ec;
      fs::create_directories(opt.out_dir, ec);
      remove_stale(opt.out_dir);
      res.wall_s = rec.wall();
      try_write_run_json(opt.out_dir, rec);
    }
  }
  return sim;
}

// The writers a run streams into while it steps, each under <name>.partial until commit.
struct OutputWriters {
  std::unique_ptr<HubCsvWriter> hub;
  std::unique_ptr<ElementsCsvWriter> elements;
  std::unique_ptr<VtkSeriesWriter> vtk;
};

// Step 2: the output folder emptied of an earlier run's files and the writers opened.
OutputWriters open_outputs(const fs::path& dir, const Simulation& sim) {
  const OutputParams& op = sim.output_params();
  OutputWriters w;
  fs::create_directories(dir);
  remove_stale(dir);
  w.hub = std::make_unique<HubCsvWriter>((dir / kHubCsv).string());
  if (op.elements) {
    w.elements = std::make_unique<ElementsCsvWriter>(
        (dir / kElementsCsv).string(), *sim.tyre().element_rows(), op.elements_contact_only);
  }
  if (op.vtk) w.vtk = std::make_unique<VtkSeriesWriter>(dir.string(), sim);
  return w;
}

// Step 3: step 0 written, then every step solved and written at its output rates.
// Returns false when interrupted (Ctrl-C): checked before each step, so the outputs hold
// every step solved.
bool run_steps(Simulation& sim, OutputWriters& w, ProgressBar& bar, RunRecord& rec) {
  const OutputParams& op = sim.output_params();
  const double eps_t = 1e-9 * sim.scenario().dt_s;
  auto element_step = [&](long n, double t) {
    return w.elements && n % op.elements_every_n_steps == 0 && t >= op.elements_t_start_s - eps_t &&
           t <= op.elements_t_end_s + eps_t;
  };
  track_peaks(rec.res->peaks, sim.tyre_output());
  w.hub->row(sim);
  if (element_step(0, 0.0)) w.elements->rows(0, 0.0);
  if (w.vtk) w.vtk->write_step(sim);
  while (!sim.done()) {
    if (interrupt_requested()) return false;
    sim.step();
    track_peaks(rec.res->peaks, sim.tyre_output());
    const long n = sim.step_index();
    const auto to = Clock::now();
    if (n % op.every_n_steps == 0 || sim.done()) w.hub->row(sim);
    if (element_step(n, sim.t())) w.elements->rows(n, sim.t());
    if (w.vtk) {
      w.vtk->track(sim);
      if (n % op.vtk_every_n_steps == 0 || sim.done()) w.vtk->write_step(sim);
    }
    rec.output_s += std::chrono::duration<double>(Clock::now() - to).count();
    bar.update(n, sim.t());
  }
  return true;
}

// An interrupted run keeps the .partial rule of a failed one: the streamed files stay
// <name>.partial (closed with every row written so far), run.json says "interrupted".
void record_interrupt(const fs::path& dir, const Simulation& sim, const OutputWriters& w,
                      RunRecord& rec, std::ostream& err) {
  RunResult& res = *rec.res;
  res.exit_code = kInterruptedExitCode;
  res.steps = sim.step_index();
  res.simulated_s = sim.t();
  std::ostringstream what;
  what << "interrupted at t = " << sim.t() << " s (step " << sim.step_index() << " of "
       << sim.total_steps() << ")";
  res.error = what.str();
  res.wall_s = rec.wall();
  err << "beamtire: " << res.error << "; partial outputs left as " << (dir / kHubCsv).string()
      << ".partial"
      << (w.vtk ? std::string(" (VTK steps written: ") + kRunPvd + ".partial)" : std::string())
      << "; status in " << (dir / kRunJson).string() << "\n";
  rec.outputs = toml::array{};
  rec.written.clear();
  try_write_run_json(dir, rec);
}

// Step 4: the streamed files renamed into place, then the rut, the resolved scenario
// and run.json, each recorded with its size.
void commit_outputs(const fs::path& dir, const Simulation& sim, const ScenarioDocument& doc,
                    OutputWriters& w, RunRecord& rec) {
  w.hub->commit();
  rec.add(dir, kHubCsv);
  if (w.elements) {
    w.elements->commit();
    rec.add(dir, kElementsCsv);
  }
  if (w.vtk) {
    const auto to = Clock::now();
    w.vtk->commit(sim);
    rec.output_s += std::chrono::duration<double>(Clock::now() - to).count();
    rec.add(dir, kRunPvd);
    rec.written.push_back(
        {std::string(kVtkDir) + "/", w.vtk->vtk_dir_bytes(), w.vtk->files_in_vtk_dir()});
    rec.outputs.push_back(std::string(kVtkDir) + "/");
  }
  if (const terrain::SoilGrid* soil = sim.soil()) {
    // The rut (current surface over the touched columns, 2 columns of margin).
    const std::string asc = soil->esri_ascii(2);
    if (!asc.empty()) {
      PartialFile f((dir / kSoilFinalAsc).string());
      f.write(asc);
      f.commit();
      rec.add(dir, kSoilFinalAsc);
      // The same surface as a GeoTIFF, in the CRS of a GDAL surface where there was one.
      terrain::write_geotiff((dir / kSoilFinalTif).string(), soil->surface_cells(2),
                             soil->georef());
      rec.add(dir, kSoilFinalTif);
    }
  }
  write_toml_file((dir / kResolvedToml).string(), doc.resolved());
  rec.add(dir, kResolvedToml);
  rec.outputs.push_back(kRunJson);
  rec.res->wall_s = rec.wall();
  write_json_file((dir / kRunJson).string(), run_json(rec));
  std::error_code ec;
  rec.written.push_back({kRunJson, fs::file_size(dir / kRunJson, ec), 1});
}

}  // namespace

RunResult run_scenario(ScenarioDocument& doc, const RunOptions& opt, std::ostream& out,
                       std::ostream& err) {
  RunResult res;
  RunRecord rec;
  rec.t0 = Clock::now();
  rec.doc = &doc;
  rec.opt = &opt;
  rec.res = &res;
  rec.started_utc = utc_now();

  std::unique_ptr<Simulation> sim = build_simulation(doc, opt, rec, err);
  if (!sim) return res;
  rec.sim = sim.get();

  res.out_dir = opt.out_dir.empty() ? sim->output_params().dir : opt.out_dir;
  const fs::path dir(res.out_dir);
  OutputWriters writers;
  try {
    writers = open_outputs(dir, *sim);
  } catch (const std::exception& e) {
    res.exit_code = 2;
    res.error = std::string("output directory ") + res.out_dir + ": " + e.what();
    err << "beamtire: error: " << res.error << "\n";
    return res;
  }

  ProgressBar bar(opt.progress, sim->total_steps(), sim->scenario().duration_s);
  try {
    if (!run_steps(*sim, writers, bar, rec)) {
      bar.finish();
      record_interrupt(dir, *sim, writers, rec, err);
      return res;
    }
    bar.finish();
    res.steps = sim->step_index();
    res.simulated_s = sim->t();
    commit_outputs(dir, *sim, doc, writers, rec);
  } catch (const std::exception& e) {
    bar.finish();
    res.exit_code = 1;
    res.error = e.what();
    res.steps = sim->step_index();
    res.simulated_s = sim->t();
    res.wall_s = rec.wall();
    err << "beamtire: run failed: " << res.error << "\n"
        << "beamtire: partial outputs left as " << (dir / kHubCsv).string() << ".partial"
        << (writers.vtk ? std::string(" (VTK steps written: ") + kRunPvd + ".partial)"
                        : std::string())
        << "; status in " << (dir / kRunJson).string() << "\n";
    rec.outputs = toml::array{};
    rec.written.clear();
    try_write_run_json(dir, rec);
    return res;
  }
  print_summary(out, res, *sim, opt, rec);
  return res;
}

}  // namespace bt::engine

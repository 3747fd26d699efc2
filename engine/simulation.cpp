#include "engine/simulation.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/ground_factory.h"
#include "engine/size_checks.h"
#include "engine/tyre_factory.h"

namespace bt::engine {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

Simulation::Simulation(ScenarioDocument& doc, const SimulationOptions& opt) {
  const auto t0 = Clock::now();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);

  // A slip-sweep file has no time history to run; point at the command that runs it.
  if (doc.has_section("slip_sweep") && !doc.has_section("scenario")) {
    throw ScenarioError(doc.file() +
                        ": a [slip_sweep] file is run with `beamtire slip-sweep FILE`, not "
                        "`beamtire run`");
  }
  SectionReader sc = doc.section("scenario");
  scenario_ = read_scenario_section(sc);
  const double steps = scenario_.duration_s / scenario_.dt_s;
  n_steps_ = std::llround(steps);
  if (std::abs(steps - static_cast<double>(n_steps_)) > 1e-6 * steps) {
    sc.fail("duration_s", "is not a whole number of dt_s steps");
  }
  SectionReader in = doc.section("integrator");
  integrator_ = read_integrator(in);
  SectionReader rg = doc.section("rig");
  RigParams rig_params = read_rig(rg, scenario_.kind);
  rig_params.finite_difference_jacobian = integrator_.finite_difference_jacobian;

  const terrain::MemoryBudget budget =
      run_memory_budget(opt.max_memory_gb, scenario_.max_memory_gb, scenario_.max_memory_where)
          .divided(opt.memory_share);
  SectionReader gr = doc.section("ground");
  ground_ = make_ground(gr, opt.scenario_dir, &doc, &soil_, &soil_description_, budget);
  gr.finish();
  // Before the tyre: its size check counts one step of element outputs.
  SectionReader out = doc.section("output");
  output_ = read_output(out, scenario_.duration_s);
  TyreBuildContext ctx;
  ctx.budget = budget;
  ctx.output_bytes_per_element = element_output_bytes(output_);
  const HubTravel travel = hub_travel(rig_params, scenario_.duration_s);
  ctx.travel_m = travel.distance_m;
  ctx.travel_spin_rad = travel.spin_rad;
  ctx.travel_label = "the hub's travel over " + sc.key_label("duration_s");
  ctx.scenario_dir = opt.scenario_dir;
  ctx.dt_s = scenario_.dt_s;
  ctx.threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  ctx.document = &doc;
  ctx.soil = soil_.get();
  SectionReader ty = doc.section("tyre");
  tyre_ = make_tyre(ty, ctx);
  ty.finish();

  if (output_.elements && tyre_->element_rows() == nullptr) {
    out.fail("elements", "the \"" + tyre_->name() + "\" tyre has no per-element results");
  }
  // Sections read through ctx.document by a tyre (e.g. [friction]) count as known.
  doc.finish({std::begin(kSections), std::end(kSections)});

  rig_ = std::make_unique<Rig>(rig_params, *tyre_, *ground_);
  if (opt.check_only) return;
  if (rig_params.settle) {
    try {
      z0_ = rig_->static_height();
    } catch (const std::runtime_error& e) {
      rg.fail("settle", e.what());
    }
  } else {
    z0_ = rig_params.q[2].initial;
  }
  newmark_ = std::make_unique<integrators::NewmarkIntegrator>(
      rig_->mass_matrix(), integrator_.newmark, integrator_.newton);
  rig_->set_step(0, scenario_.dt_s);
  newmark_->initialize(*rig_, 0.0, rig_->initial_q(), rig_->initial_v());
  check_finite();
  times_.setup_s = seconds_since(t0);
  tyre_setup_s_ = rig_->counters().tyre_seconds;
  tyre_stages_setup_ = tyre_->stage_seconds();
}

Simulation::~Simulation() = default;

std::string Simulation::ground_description() const {
  if (!soil_) return ground_->describe();
  return soil_description_ + " over " + ground_->describe();
}

void Simulation::step() {
  if (done()) return;
  const long next = step_ + 1;
  const double dt = scenario_.dt_s;

  auto t0 = Clock::now();
  rig_->set_step(next, dt);
  report_ = newmark_->step(*rig_, dt);
  times_.solve_s += seconds_since(t0);

  counters_.newton_iterations += report_.iterations;
  counters_.newton_iterations_max = std::max(counters_.newton_iterations_max, report_.iterations);
  if (report_.used_fd) ++counters_.fd_jacobian_steps;

  t0 = Clock::now();
  StepContext ctx;
  ctx.t_s = static_cast<double>(next) * dt;
  ctx.dt_s = dt;
  ctx.step = next;
  // The tyre commits the state it evaluated last (no new evaluation); after a linear
  // step (NewtonOptions) the accepted state differs from it within the linear-step
  // bound, and the rim state reported from here on is the accepted one.
  tyre_->commit(rig_->last_rim(), *ground_, ctx);
  if (report_.linear_accept) rig_->report_state(ctx.t_s, newmark_->q(), newmark_->v());
  times_.commit_s += seconds_since(t0);

  step_ = next;
  t0 = Clock::now();
  check_finite();
  if (!report_.converged) {
    ++counters_.newton_failures;
    if (integrator_.stop_on_newton_failure) {
      std::ostringstream s;
      s << "Newton iterations did not converge at step " << step_ << " (t = " << t()
        << " s): residual " << report_.residual << " after " << report_.iterations
        << " iterations; try a smaller [scenario] dt_s, or [integrator] newton_failure = "
           "\"continue\"";
      throw RunError(s.str());
    }
  }
  times_.checks_s += seconds_since(t0);
}

void Simulation::check_finite() const {
  const RimState& r = rim();
  const TyreOutput& o = tyre_output();
  const struct {
    const char* name;
    double v;
  } q[] = {{"x_m", r.p_W.x()},         {"y_m", r.p_W.y()},
           {"z_m", r.p_W.z()},         {"phi_rad", r.phi_rad},
           {"vx_mps", r.v_W.x()},      {"vy_mps", r.v_W.y()},
           {"vz_mps", r.v_W.z()},      {"omega_radps", r.omega_radps},
           {"Fx_world_N", o.F_W.x()},  {"Fy_world_N", o.F_W.y()},
           {"Fz_world_N", o.F_W.z()},  {"Mx_world_Nm", o.M_W.x()},
           {"My_world_Nm", o.M_W.y()}, {"Mz_world_Nm", o.M_W.z()},
           {"Fx_N", o.F_H.x()},        {"Fy_N", o.F_H.y()},
           {"Fz_N", o.F_H.z()},        {"Mx_Nm", o.M_H.x()},
           {"My_Nm", o.M_H.y()},       {"Mz_Nm", o.M_H.z()}};
  for (const auto& e : q) {
    if (!std::isfinite(e.v)) {
      std::ostringstream s;
      s << "non-finite " << e.name << " (" << e.v << ") at step " << step_ << " (t = " << t()
        << " s)";
      throw RunError(s.str());
    }
  }
  const Eigen::VectorXd& a = newmark_->a();
  for (int i = 0; i < 4; ++i) {
    const int k = rig_->free_index()[i];
    if (k >= 0 && !std::isfinite(a[k])) {
      std::ostringstream s;
      s << "non-finite acceleration of " << kCoordinateNames[i] << " at step " << step_
        << " (t = " << t() << " s)";
      throw RunError(s.str());
    }
  }
}

Eigen::Vector4d Simulation::acceleration() const {
  Eigen::Vector4d acc;
  for (int i = 0; i < 4; ++i) {
    const int k = rig_->free_index()[i];
    acc[i] = k >= 0 ? newmark_->a()[k] : rig_->params().q[i].acceleration(t());
  }
  return acc;
}

StageTimes Simulation::times() const {
  StageTimes s = times_;
  s.tyre_s = rig_->counters().tyre_seconds - tyre_setup_s_;
  return s;
}

std::vector<std::pair<std::string, double>> Simulation::tyre_stage_seconds() const {
  std::vector<std::pair<std::string, double>> v = tyre_->stage_seconds();
  for (std::size_t k = 0; k < v.size() && k < tyre_stages_setup_.size(); ++k)
    v[k].second -= tyre_stages_setup_[k].second;
  return v;
}

SimulationCounters Simulation::counters() const {
  SimulationCounters c = counters_;
  c.tyre_evaluations = rig_->counters().tyre_evaluations;
  c.tyre_jacobians = rig_->counters().tyre_jacobians;
  return c;
}

}  // namespace bt::engine

#include "engine/scenario.h"

#include <cmath>

namespace bt::engine {

ScenarioParams read_scenario_section(SectionReader& s) {
  ScenarioParams p;
  p.kind = parse_kind(s.string("kind", "drop", {"drop", "pull", "spin_up"}));
  p.duration_s =
      s.number("duration_s", p.kind == ScenarioKind::drop ? 1.0 : 2.0, Range::positive());
  p.dt_s = s.number("dt_s", p.dt_s, Range::closed(1e-7, 1.0));
  if (p.dt_s > p.duration_s) s.fail("dt_s", "is longer than duration_s");
  if (p.duration_s / p.dt_s > 1e10) s.fail("dt_s", "gives more than 1e10 steps");
  p.description = s.string("description", "");
  p.max_memory_gb = s.number("max_memory_gb", 0.0, Range::non_negative());
  p.max_memory_where = s.key_label("max_memory_gb");
  s.finish();
  return p;
}

IntegratorSettings read_integrator(SectionReader& s) {
  IntegratorSettings g;
  g.newmark.beta = s.number("beta", 0.25, Range::closed(0.0, 0.5));
  g.newmark.gamma = s.number("gamma", 0.5, Range::closed(0.5, 1.0));
  g.newton.max_iterations =
      static_cast<int>(s.integer("newton_max_iterations", g.newton.max_iterations, 1, 1000));
  g.newton.residual_rel_tol =
      s.number("newton_rel_tol", g.newton.residual_rel_tol, Range::closed(0.0, 1e-2));
  g.newton.residual_abs_tol =
      s.number("newton_abs_tol_N", g.newton.residual_abs_tol, Range::non_negative());
  if (g.newton.residual_rel_tol == 0.0 && g.newton.residual_abs_tol == 0.0) {
    s.fail("newton_abs_tol_N", "and newton_rel_tol cannot both be 0");
  }
  g.finite_difference_jacobian =
      s.string("jacobian", "tyre", {"tyre", "finite_difference"}) == "finite_difference";
  g.stop_on_newton_failure = s.string("newton_failure", "error", {"error", "continue"}) == "error";
  s.finish();
  return g;
}

OutputParams read_output(SectionReader& s, double duration_s) {
  OutputParams o;
  o.dir = s.string("dir", o.dir);
  if (o.dir.empty()) s.fail("dir", "must not be empty");
  o.every_n_steps = s.integer("every_n_steps", o.every_n_steps, 1, 1000000000);
  o.elements = s.boolean("elements", o.elements);
  o.elements_every_n_steps =
      s.integer("elements_every_n_steps", o.elements_every_n_steps, 1, 1000000000);
  o.elements_contact_only = s.boolean("elements_contact_only", o.elements_contact_only);
  o.elements_t_start_s = s.number("elements_t_start_s", 0.0, Range::non_negative());
  o.elements_t_end_s = s.number("elements_t_end_s", duration_s, Range::non_negative());
  if (o.elements_t_end_s < o.elements_t_start_s) {
    s.fail("elements_t_end_s", "is before elements_t_start_s");
  }
  o.vtk = s.boolean("vtk", o.vtk);
  o.vtk_every_n_steps = s.integer("vtk_every_n_steps", o.vtk_every_n_steps, 1, 1000000000);
  s.finish();
  return o;
}

}  // namespace bt::engine

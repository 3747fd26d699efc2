// The "spring" tyre: a point-contact radial spring-damper on the ground.
//
//   F_z = max(k delta + c d(delta)/dt, 0)
//
// delta is the penetration of the undeformed tyre circle into the ground, measured
// along the wheel's downward radial ray (in the wheel plane, perpendicular to the spin
// axis). This is the vertical law of the thesis's Magic Formula implementation (eq.
// 2.1-2.2, with a zero crown radius). The force acts at the
// ray's ground point along the ground normal; there is no tangential force, so the
// spring tyre carries load but neither traction nor side force.
#pragma once

#include "engine/scenario_reader.h"
#include "engine/tyre_model.h"

namespace bt::engine {

struct SpringTyreParams {
  double unloaded_radius_m = 0.305;  // (m) thesis r_ref
  double stiffness_Npm = 2.0e5;      // (N/m) radial stiffness k
  double damping_Nspm = 500.0;       // (N s/m) radial damping c
};

// Reads the spring tyre's keys from [tyre] (model already read by the factory).
SpringTyreParams read_spring_tyre(SectionReader& tyre);

class SpringTyre final : public TyreModel {
 public:
  explicit SpringTyre(const SpringTyreParams& p) : p_(p) {}
  std::string name() const override { return "spring"; }
  void evaluate(const RimState& rim, const contact::Ground& ground, const StepContext& ctx,
                TyreOutput& out, TyreJacobian* jac) override;
  bool jacobian(TyreJacobian& jac) override;
  const SpringTyreParams& params() const { return p_; }

 private:
  void evaluate_spring(const RimState& rim, const contact::Ground& ground, TyreOutput& out,
                       TyreJacobian& jac);
  SpringTyreParams p_;
  TyreJacobian last_jac_;  // of the last evaluation
};

}  // namespace bt::engine

// The "beam" tyre: beamtire::BeamTyre (the thesis's rim-anchored beam-spring tread net,
// docs/beam-tyre.md) behind TyreModel, plus its per-element rows for elements.csv.
//
// [tyre] keys (model = "beam"):
//   n_circ, n_lat                      elements around / layers across (thesis: 60 x 4)
//   unloaded_radius_m, rim_radius_m, width_m
//   stiffness = "element" | "distributed" | "beam"
//     element:     k_theta_axial_Npm, k_theta_lateral_Npm, k_z_axial_Npm,
//                  k_z_lateral_Npm, k_r_axial_Npm, k_r_lateral_Npm (per element)
//     distributed: K_r_axial_Npm3, K_r_lateral_Npm3 (per tread area),
//                  S_theta_axial_Npm, S_theta_lateral_Npm, S_z_axial_Npm, S_z_lateral_Npm
//                  (membrane); default: the thesis's 1080-element values
//     beam:        [tyre.beam_circ], [tyre.beam_lat], [tyre.beam_radial] with
//                  E_Pa, A_m2, I_m4, L_m (k_axial = EA/L, k_lateral = 3EI/L^3)
//   damping_r_Nspm                     Kelvin-Voigt damper per radial beam
//   green_tol, solve_tol_m             truncation and solver tolerances
#pragma once

#include <memory>

#include "beamtire/beam_tyre.h"
#include "engine/scenario_reader.h"
#include "engine/tyre_factory.h"
#include "engine/tyre_model.h"

namespace bt::engine {

// Reads the beam keys of [tyre] (model already read by the factory).
// With ctx, the size is checked against ctx->budget (engine/size_checks.h) right after
// n_circ and n_lat are read, before the rest of the section or any allocation.
beamtire::BeamTyreParams read_beam_tyre(SectionReader& tyre, const TyreBuildContext* ctx = nullptr);

class BeamTyreModel final : public TyreModel, public ElementRows {
 public:
  explicit BeamTyreModel(const beamtire::BeamTyreParams& p);
  std::string name() const override { return "beam"; }
  void evaluate(const RimState& rim, const contact::Ground& ground, const StepContext& ctx,
                TyreOutput& out, TyreJacobian* jac) override;
  // From the state of the last evaluate() (BeamTyre::jacobian).
  bool jacobian(TyreJacobian& jac) override;
  void commit(const RimState& rim, const contact::Ground& ground, const StepContext& ctx) override;
  const ElementRows* element_rows() const override { return this; }
  std::vector<std::pair<std::string, double>> stage_seconds() const override;

  std::string csv_header() const override;
  void fill_fields(ElementFields& f) const override;
  void append_csv_rows(std::string& buf, long step, double t_s, bool contact_only) const override;

  // A friction law for the tangential directions; the model owns it.
  void set_friction(std::unique_ptr<beamtire::TangentialLaw> law);

  beamtire::BeamTyre& tyre() { return tyre_; }
  const beamtire::BeamTyre& tyre() const { return tyre_; }

 private:
  static beamtire::RimPose pose(const RimState& rim);
  beamtire::BeamTyre tyre_;
  std::unique_ptr<beamtire::TangentialLaw> law_;
};

}  // namespace bt::engine

// The "magic_formula" tyre: the Magic Formula tyre of magicformula/mf_tyre.h (contact
// point, vertical law, slip kinematics, transient model, steady-state MF) behind
// TyreModel, on the same rig and ground as the beam tyre. This file only reads the
// scenario keys and converts between the rig's and the tyre's types. No analytic
// Jacobian: the rig uses finite differences (the transient state makes the force
// depend on the whole step).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/scenario_reader.h"
#include "engine/tyre_factory.h"
#include "engine/tyre_model.h"
#include "magicformula/mf_tyre.h"

namespace bt::engine {

// Reads the magic_formula keys of [tyre] (model already read by the factory), loads the
// property file and builds the tyre. Errors name the scenario file, line and key (a
// property-file error is reported under [tyre] property_file with the file's own
// file:line:key).
std::unique_ptr<TyreModel> make_mf_tyre(SectionReader& tyre, const TyreBuildContext& ctx);

class MfTyreModel final : public TyreModel {
 public:
  MfTyreModel(const mf::MfTyreSettings& s, mf::MfPropertyFile file);

  std::string name() const override { return "magic_formula"; }
  void evaluate(const RimState& rim, const contact::Ground& ground, const StepContext& ctx,
                TyreOutput& out, TyreJacobian* jac) override;
  void commit(const RimState& rim, const contact::Ground& ground, const StepContext& ctx) override;
  std::vector<std::string> defaulted_coefficients() const override;

  const mf::MfTyre& tyre() const { return tyre_; }
  const mf::MfModel& model() const { return tyre_.model(); }
  const mf::MfTyreSettings& settings() const { return tyre_.settings(); }

 private:
  mf::MfTyre tyre_;
};

}  // namespace bt::engine

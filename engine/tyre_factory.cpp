#include "engine/tyre_factory.h"

#include "engine/friction_factory.h"
#include "engine/tyre_beam.h"
#include "engine/tyre_mf.h"
#include "engine/tyre_spring.h"

namespace bt::engine {

std::unique_ptr<TyreModel> make_tyre(SectionReader& tyre, const TyreBuildContext& ctx) {
  (void)ctx;
  // Each model adds one branch here and reads its own keys; the list in the error
  // message below names them all.
  const std::string model = tyre.string("model", "spring");
  if (ctx.soil && model != "beam") {
    tyre.fail("model", "\"" + model +
                           "\" cannot run on [ground] type = \"soil\": only the beam tyre has a "
                           "contact patch that loads the soil columns (use model = \"beam\")");
  }
  if (model == "spring") {
    return std::make_unique<SpringTyre>(read_spring_tyre(tyre));
  } else if (model == "magic_formula") {
    return make_mf_tyre(tyre, ctx);
  } else if (model == "beam") {
    auto beam = std::make_unique<BeamTyreModel>(read_beam_tyre(tyre, &ctx));
    if (ctx.document) {
      // [friction]: the tangential law of the tread (engine/friction_factory.h).
      SectionReader fr = ctx.document->section("friction");
      beam->set_friction(make_friction_law(fr, beam->tyre().params()));
    }
    if (ctx.soil) beam->tyre().set_soil(ctx.soil);
    return beam;
  }
  tyre.fail("model", "\"" + model + "\" is not a tyre model (spring, magic_formula, beam)");
}

}  // namespace bt::engine

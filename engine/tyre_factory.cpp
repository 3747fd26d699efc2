#include "engine/tyre_factory.h"

#include <sstream>

#include "engine/friction_factory.h"
#include "engine/tyre_beam.h"
#include "engine/tyre_mf.h"
#include "engine/tyre_spring.h"

namespace bt::engine {

namespace {

// Columns wider than twice the tread's element spacing leave rows of elements without
// soil at alternate steps: sinkage and motion resistance are then not converged (the
// wheel may even turn backwards), so such a run is refused (docs/soil.md).
void check_soil_cell(const beamtire::BeamTyreParams& p, const TyreBuildContext& ctx) {
  if (!ctx.soil || !ctx.document) return;
  const double cell_m = ctx.soil->cell_m(), limit_m = 2.0 * p.h_circ_m();
  if (cell_m <= limit_m * (1.0 + 1e-9)) return;
  const ScenarioDocument& d = *ctx.document;
  std::ostringstream m;
  m << d.file() << ": " << d.key_label("soil", "cell_m") << " = " << cell_m
    << " m is wider than twice the tread's element spacing h_c = 2 pi r_ref / n_circ = "
    << 1e3 * p.h_circ_m() << " mm (" << d.key_label("tyre", "n_circ") << " = " << p.n_circ << ", "
    << d.key_label("tyre", "unloaded_radius_m") << " = " << p.r_ref_m
    << " m): on columns that coarse, rows of elements own soil only at alternate steps and "
       "sinkage and motion resistance are not converged; use soil.cell_m <= "
    << limit_m << " m (h_c / 2 or less for converged answers, docs/soil.md)";
  throw ScenarioError(m.str());
}

}  // namespace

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
    const beamtire::BeamTyreParams params = read_beam_tyre(tyre, &ctx);
    check_soil_cell(params, ctx);
    auto beam = std::make_unique<BeamTyreModel>(params);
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

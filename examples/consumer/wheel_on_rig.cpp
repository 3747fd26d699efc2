// Embeds the engine in another program: runs a scenario on the rig with the library API
// (no files written) and evaluates a Magic Formula tyre, the two things a vehicle code
// asks of a tyre model.
//
//   wheel_on_rig SCENARIO.toml [TYRE.tir]
//
// Prints "name value" pairs: the hub state at the end of the run and, with a .tir file,
// the lateral force and aligning moment at 4 degrees of slip at the file's nominal load.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: wheel_on_rig SCENARIO.toml [TYRE.tir]\n");
    return 2;
  }
  try {
    const std::string path = argv[1];
    bt::engine::ScenarioDocument doc = bt::engine::ScenarioDocument::from_file(path);
    bt::engine::SimulationOptions opt;
    opt.threads = 1;
    opt.scenario_dir = std::filesystem::path(path).parent_path().string();
    bt::engine::Simulation sim(doc, opt);
    while (!sim.done()) sim.step();
    const bt::engine::RimState& rim = sim.rim();
    const bt::engine::TyreOutput& out = sim.tyre_output();
    std::printf("tyre %s steps %ld t_s %.6f\n", sim.tyre().name().c_str(), sim.step_index(),
                sim.t());
    std::printf("z_m %.9g vz_mps %.9g Fz_N %.9g\n", rim.p_W.z(), rim.v_W.z(), out.F_H.z());
    std::printf("mass_kg %.9g extra_load_N %.9g gravity_mps2 %.9g\n", sim.rig_params().mass_kg,
                sim.rig_params().extra_load_N, sim.rig_params().gravity_mps2);
    if (argc > 2) {
      const bt::mf::MfModel mf(bt::mf::load_tir(argv[2]));
      bt::mf::MfInput in;
      in.Fz_N = mf.params().FNOMIN;
      in.alpha_rad = 4.0 * M_PI / 180.0;
      in.Vx_mps = 16.7;
      const bt::mf::MfOutput r = mf.evaluate(in);
      std::printf("mf_Fz_N %.9g mf_alpha_rad %.9g mf_Fy_N %.9g mf_Mz_Nm %.9g\n", in.Fz_N,
                  in.alpha_rad, r.Fy_N, r.Mz_Nm);
    }
  } catch (const bt::engine::ScenarioError& e) {
    std::fprintf(stderr, "wheel_on_rig: bad input: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wheel_on_rig: %s\n", e.what());
    return 1;
  }
  return 0;
}

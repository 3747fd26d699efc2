#include "engine/tyre_mf.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "magicformula/mf_property_file.h"

namespace bt::engine {

namespace {

mf::MfWheelPose pose_of(const RimState& rim) {
  mf::MfWheelPose p;
  p.p_W = rim.p_W;
  p.v_W = rim.v_W;
  p.R_WC = wheel_frame(rim.yaw_rad, rim.camber_rad);
  p.omega_radps = rim.omega_radps;
  p.yaw_rad = rim.yaw_rad;
  return p;
}

// The coefficients a file leaves at their defaults go to stderr once per file and
// process (a sweep or slip sweep builds the tyre many times), and into run.json.
void report_defaulted_once(const mf::MfParams& p) {
  const std::string report = mf::defaulted_coefficients_report(p);
  if (report.empty()) return;
  static std::mutex mutex;
  static std::set<std::string> reported;
  const std::lock_guard<std::mutex> lock(mutex);
  if (reported.insert(p.source_file).second) std::cerr << "beamtire: warning: " << report << "\n";
}

mf::MfStep step_of(const StepContext& ctx) {
  mf::MfStep s;
  s.t_s = ctx.t_s;
  s.dt_s = ctx.dt_s;
  s.step = ctx.step;
  return s;
}

}  // namespace

std::unique_ptr<TyreModel> make_mf_tyre(SectionReader& tyre, const TyreBuildContext& ctx) {
  mf::MfTyreSettings s;
  const std::string file = tyre.string("property_file", "");
  if (file.empty()) tyre.fail("property_file", "required: path of a .tir or .tire file");
  std::filesystem::path path(file);
  if (path.is_relative() && !ctx.scenario_dir.empty())
    path = std::filesystem::path(ctx.scenario_dir) / path;
  const std::string property_file = path.lexically_normal().string();
  s.turn_slip = tyre.boolean("turn_slip", s.turn_slip);
  s.limits = tyre.boolean("limits", s.limits);
  const std::string mount = tyre.string("mount", "as_file", {"as_file", "left", "right"});
  s.mount = mount == "left"    ? mf::MfOptions::Mount::left
            : mount == "right" ? mf::MfOptions::Mount::right
                               : mf::MfOptions::Mount::as_file;

  // strict_tir: refuse a .tir that leaves out coefficients its FITTYP needs.
  const bool strict = tyre.boolean("strict_tir", false);
  mf::MfPropertyFile loaded;
  try {
    loaded = mf::load_property_file(property_file, strict);
  } catch (const std::exception& e) {
    tyre.fail("property_file", e.what());
  }
  report_defaulted_once(loaded.params);
  mf::MfParams& params = loaded.params;

  // Relaxation: the scenario's `transient` when given, else the dynamics digit of the
  // file's USE_MODE (1 steady state; 2, 3 relaxation; 4, 5 the MF-Swift rigid ring,
  // not implemented: the scenario must choose), else the single contact point model.
  {
    const mf::MfUseMode& u = params.use_mode;
    bool def = s.transient;
    if (u.given && !tyre.has("transient")) {
      if (u.dynamics >= 4) {
        tyre.fail("property_file",
                  "USE_MODE " + std::to_string(u.value) +
                      " asks for the rigid-ring (MF-Swift) dynamics, which this engine does not "
                      "implement; set transient = true (single contact point) or false (steady "
                      "state)");
      }
      def = u.dynamics >= 2;
    }
    s.transient = tyre.boolean("transient", def);
  }

  // Defaults that come from the file.
  params.VERTICAL_DAMPING =
      tyre.number("vertical_damping_Nspm", params.VERTICAL_DAMPING, Range::non_negative());
  const mf::MfModel probe(params);
  mf::MfInput nominal;
  nominal.Fz_N = params.nominal_load_N();
  nominal.Vx_mps = params.LONGVL;
  const mf::MfOutput o = probe.evaluate(nominal);
  mf::TransientParams& tp = s.transient_params;
  tp.v_low_mps = tyre.number("low_speed_mps", params.VXLOW, Range::positive());
  // MF-Tyre's DAMP_VLOW is a time constant times the carcass stiffness; without it,
  // 10 ms: about critical damping of the spin/carcass mode of a passenger-car wheel
  // (I = 1 kg m^2, r = 0.3 m, C_x = 4e5 N/m).
  const double tau = params.DAMP_VLOW > 0.0 ? params.DAMP_VLOW : 0.01;
  tp.damping_x_Nspm =
      tyre.number("low_speed_damping_x_Nspm", tau * o.Cx_Npm, Range::non_negative());
  tp.damping_y_Nspm =
      tyre.number("low_speed_damping_y_Nspm", tau * o.Cy_Npm, Range::non_negative());
  const double kmax_file = std::min(-params.KPUMIN, params.KPUMAX);
  tp.kappa_max =
      tyre.number("kappa_max", std::isfinite(kmax_file) ? kmax_file : 1.5, Range::positive());
  const double amax_file = std::min({-params.ALPMIN, params.ALPMAX, M_PI / 4.0});
  tp.tan_alpha_max = tyre.number("tan_alpha_max", std::tan(amax_file), Range::positive());
  if (s.transient && !(o.sigmax_m > 0.0 && o.sigmay_m > 0.0)) {
    tyre.fail("transient",
              "the property file gives no relaxation lengths (PTX1/PTY1 or "
              "LONGITUDINAL_STIFFNESS/LATERAL_STIFFNESS); use transient = false");
  }
  return std::make_unique<MfTyreModel>(s, std::move(loaded));
}

MfTyreModel::MfTyreModel(const mf::MfTyreSettings& s, mf::MfPropertyFile file)
    : tyre_(s, std::move(file)) {}

void MfTyreModel::evaluate(const RimState& rim, const contact::Ground& ground,
                           const StepContext& ctx, TyreOutput& out, TyreJacobian* jac) {
  const mf::MfTyreResult r = tyre_.evaluate(pose_of(rim), ground, step_of(ctx));
  out = TyreOutput{};
  out.F_W = r.F_W;
  out.M_W = r.M_W;
  out.F_H = r.F_H;
  out.M_H = r.M_H;
  out.p_contact_W = r.p_contact_W;
  out.slip = r.kappa;
  out.slip_angle_rad = r.alpha_rad;
  out.loaded_radius_m = r.loaded_radius_m;
  out.in_contact = r.in_contact;
  if (jac != nullptr) *jac = TyreJacobian{};  // valid = false: finite differences
}

std::vector<std::string> MfTyreModel::defaulted_coefficients() const {
  const mf::MfParams& p = tyre_.file().params;
  std::vector<std::string> v = p.defaulted_required;
  v.insert(v.end(), p.defaulted_other.begin(), p.defaulted_other.end());
  return v;
}

void MfTyreModel::commit(const RimState& rim, const contact::Ground& ground,
                         const StepContext& ctx) {
  tyre_.commit(pose_of(rim), ground, step_of(ctx));
}

}  // namespace bt::engine

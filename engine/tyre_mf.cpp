#include "engine/tyre_mf.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "magicformula/mf_tir_reader.h"

namespace bt::engine {

namespace {

constexpr double kSigmaFloor_m = 1e-3;  // relaxation lengths at vanishing load
constexpr double kVelEps_mps = 1e-6;    // steady-state slip denominators

}  // namespace

std::unique_ptr<TyreModel> make_mf_tyre(SectionReader& tyre, const TyreBuildContext& ctx) {
  MfTyreSettings s;
  const std::string file = tyre.string("property_file", "");
  if (file.empty()) tyre.fail("property_file", "required: path of a .tir or .tire file");
  std::filesystem::path path(file);
  if (path.is_relative() && !ctx.scenario_dir.empty())
    path = std::filesystem::path(ctx.scenario_dir) / path;
  s.property_file = path.lexically_normal().string();
  s.turn_slip = tyre.boolean("turn_slip", s.turn_slip);
  s.limits = tyre.boolean("limits", s.limits);
  const std::string mount = tyre.string("mount", "as_file", {"as_file", "left", "right"});
  s.mount = mount == "left"    ? mf::MfOptions::Mount::kLeft
            : mount == "right" ? mf::MfOptions::Mount::kRight
                               : mf::MfOptions::Mount::kAsFile;

  mf::MfParams params;
  std::optional<mf::TireFile> thesis;
  try {
    if (mf::is_thesis_tire_path(s.property_file)) {
      thesis = mf::load_tire_file(s.property_file);
      params = thesis->params;
    } else {
      params = mf::load_tir(s.property_file);
    }
  } catch (const std::exception& e) {
    tyre.fail("property_file", e.what());
  }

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
  s.vertical_damping_Nspm =
      tyre.number("vertical_damping_Nspm", params.VERTICAL_DAMPING, Range::non_negative());
  params.VERTICAL_DAMPING = s.vertical_damping_Nspm;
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
  return std::make_unique<MfTyre>(s, std::move(params), std::move(thesis));
}

MfTyre::MfTyre(const MfTyreSettings& s, mf::MfParams params, std::optional<mf::TireFile> thesis)
    : s_(s), model_(std::make_unique<mf::MfModel>(std::move(params))), thesis_(std::move(thesis)) {
  opt_.turn_slip = s_.turn_slip;
  opt_.limits = s_.limits;
  opt_.mount = s_.mount;
}

void MfTyre::compute(const RimState& rim, const contact::Ground& ground, const StepContext& ctx,
                     Eval& e) const {
  const mf::MfParams& p = model_->params();
  const double R0 = p.UNLOADED_RADIUS;
  e = Eval{};
  e.out.loaded_radius_m = R0;

  const Eigen::Matrix3d R_WC = wheel_frame(rim.yaw_rad, rim.camber_rad);
  const Eigen::Vector3d y_C = R_WC.col(1), z_C = R_WC.col(2);

  // 1. Contact point: aim along -z_C, then perpendicular to x_H in the wheel plane.
  contact::Ray ray;
  ray.origin_W = rim.p_W;
  ray.dir_W = -z_C;
  ray.t_max_m = 1.5 * R0;
  contact::RayHit hit = ground.cast_ray(ray);
  if (!hit.hit()) return;
  Eigen::Vector3d n = hit.normal_W;
  Eigen::Vector3d x_H = y_C.cross(n);
  if (x_H.norm() < 1e-9) return;  // wheel lying flat on the road
  x_H.normalize();
  Eigen::Vector3d d = -x_H.cross(y_C).normalized();
  ray.dir_W = d;
  const contact::RayHit hit2 = ground.cast_ray(ray);
  if (hit2.hit()) {
    hit = hit2;
    n = hit.normal_W;
    x_H = y_C.cross(n).normalized();
    d = -x_H.cross(y_C).normalized();
  }
  const Eigen::Vector3d y_H = n.cross(x_H);
  const double rl = hit.t_m;
  const Eigen::Vector3d r_HC = rl * d;  // hub -> contact point
  e.out.loaded_radius_m = rl;
  e.out.p_contact_W = rim.p_W + r_HC;

  // 2. Vertical load from the deflection.
  const double gamma = std::asin(std::clamp(y_C.dot(n), -1.0, 1.0));
  const double omega = rim.omega_radps;
  const double closing = -n.dot(d);
  if (!(closing > 1e-9)) return;
  const double rl_rate = n.dot(rim.v_W) / closing;
  double rho = 0.0, rho_rate = 0.0;
  if (thesis_) {
    rho = mf::thesis_deflection_m(*thesis_, rl, gamma);
    rho_rate = -rl_rate * std::cos(gamma);
  } else {
    rho = model_->free_radius_m(omega) - rl;
    rho_rate = -rl_rate;
  }
  if (!(rho > 0.0)) return;
  mf::MfVerticalInput vin;
  vin.deflection_m = rho;
  vin.deflection_rate_mps = rho_rate;
  vin.Fx_N = Fx_N_;
  vin.Fy_N = Fy_N_;
  vin.gamma_rad = gamma;
  vin.omega_radps = omega;
  const double Fz = model_->vertical_force(vin).Fz_N;
  if (!(Fz > 0.0)) return;
  e.contact = true;

  // 3. Slip velocities of the contact point (it moves with the hub on the rig).
  const double vcx = rim.v_W.dot(x_H);
  const double vcy = rim.v_W.dot(y_H);
  const double Re = model_->effective_rolling_radius_m(Fz, omega);
  const mf::TransientParams& tp = s_.transient_params;
  double psidot = 0.0;
  if (have_committed_ && ctx.dt_s > 0.0) psidot = (rim.yaw_rad - yaw_rad_) / ctx.dt_s;
  e.kin.vcx_mps = vcx;
  e.kin.vsx_mps = vcx - omega * Re;
  e.kin.vsy_mps = vcy;
  e.kin.gamma_rad = gamma;
  e.kin.phit_1pm = -psidot / std::max(std::abs(vcx), tp.v_low_mps);

  mf::MfInput in;
  in.Fz_N = Fz;
  in.Vx_mps = vcx;
  in.omega_radps = omega;
  in.gamma_rad = gamma;
  in.phit_1pm = e.kin.phit_1pm;

  // 4. Relaxation lengths at this load and the transient slips.
  if (s_.transient) {
    const mf::MfOutput o0 = model_->evaluate_forces(in, opt_);
    e.sigma.sigma_kappa_m = std::max(o0.sigmax_m, kSigmaFloor_m);
    e.sigma.sigma_alpha_m = std::max(o0.sigmay_m, kSigmaFloor_m);
    if (std::abs(o0.Kxk_N) > 0.0) e.sigma.kappa_slide = std::abs(o0.mux * Fz / o0.Kxk_N);
    if (std::abs(o0.Kya_Nprad) > 0.0)
      e.sigma.tan_alpha_slide = std::abs(o0.muy * Fz / o0.Kya_Nprad);
    const mf::TransientState s0 = have_committed_ ? state_ : mf::TransientState{};
    const mf::ContactKinematics& k0 = have_committed_ ? kin_ : e.kin;
    const mf::RelaxationLengths& sg0 = have_committed_ ? sigma_ : e.sigma;
    // Step 0 (the initial acceleration) and static evaluations see the state as it is.
    const bool step_on = ctx.dt_s > 0.0 && ctx.step > 0;
    e.state = step_on ? mf::advance(s0, k0, e.kin, sg0, e.sigma, ctx.dt_s, tp) : s0;
    const mf::TransientSlip ts =
        mf::transient_slip(e.state, e.kin, e.sigma, o0.Kxk_N, o0.Kya_Nprad, tp);
    in.kappa = ts.kappa;
    in.alpha_rad = ts.alpha_rad;
    in.gamma_rad = ts.gamma_rad;
    in.phit_1pm = ts.phit_1pm;
    // The transient model is the low-speed treatment: keep the steady-state
    // evaluator's own low-speed slip reduction (below VXLOW) out of it.
    if (std::abs(vcx) < p.VXLOW) in.Vx_mps = std::copysign(p.VXLOW, vcx);
  } else {
    const double den = std::max(std::abs(vcx), kVelEps_mps);
    in.kappa = -e.kin.vsx_mps / den;
    in.alpha_rad = std::atan(vcy / den);
  }

  // 5. Steady-state Magic Formula with these slips; wrench at the hub.
  const mf::MfOutput o = model_->evaluate_forces(in, opt_);
  double My = o.My_Nm;
  if (thesis_) My = mf::thesis_rolling_resistance_Nm(*thesis_, Fz, o.Fx_N, Re * omega);
  e.Fx_N = o.Fx_N;
  e.Fy_N = o.Fy_N;
  e.out.F_H = Eigen::Vector3d(o.Fx_N, o.Fy_N, Fz);
  e.out.M_H = Eigen::Vector3d(o.Mx_Nm, My, o.Mz_Nm);
  e.out.F_W = o.Fx_N * x_H + o.Fy_N * y_H + Fz * n;
  e.out.M_W = r_HC.cross(e.out.F_W) + o.Mx_Nm * x_H + My * y_H + o.Mz_Nm * n;
  e.out.slip = in.kappa;
  e.out.slip_angle_rad = in.alpha_rad;
  e.out.in_contact = true;
}

void MfTyre::evaluate(const RimState& rim, const contact::Ground& ground, const StepContext& ctx,
                      TyreOutput& out, TyreJacobian* jac) {
  Eval e;
  compute(rim, ground, ctx, e);
  out = e.out;
  if (jac != nullptr) *jac = TyreJacobian{};  // valid = false: finite differences
}

void MfTyre::commit(const RimState& rim, const contact::Ground& ground, const StepContext& ctx) {
  Eval e;
  compute(rim, ground, ctx, e);
  const mf::TransientState& s = e.state;
  if (!(std::isfinite(s.u_m) && std::isfinite(s.v_m) && std::isfinite(s.gamma_rad) &&
        std::isfinite(s.phit_1pm))) {
    std::ostringstream os;
    os << "magic_formula tyre: non-finite transient state (u = " << s.u_m << " m, v = " << s.v_m
       << " m) at step " << ctx.step << ", t = " << ctx.t_s << " s";
    throw std::runtime_error(os.str());
  }
  // Out of contact the carcass deflection springs back: the state restarts at zero.
  state_ = e.contact ? e.state : mf::TransientState{};
  kin_ = e.kin;
  sigma_ = e.contact ? e.sigma : mf::RelaxationLengths{};
  yaw_rad_ = rim.yaw_rad;
  Fx_N_ = e.Fx_N;
  Fy_N_ = e.Fy_N;
  have_committed_ = e.contact;
}

}  // namespace bt::engine

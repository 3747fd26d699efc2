#include "magicformula/mf_tyre.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace bt::mf {

namespace {

constexpr double kSigmaFloor_m = 1e-3;  // relaxation lengths at vanishing load
constexpr double kVelEps_mps = 1e-6;    // steady-state slip denominators

// Contact point C below the hub: where the wheel plane meets the road, along the
// direction d in the wheel plane perpendicular to x_H.
struct ContactPoint {
  bool found = false;
  double rl_m = 0.0;          // (m) loaded radius, hub to C along d
  Eigen::Vector3d n, x_H, d;  // road normal, wheel-plane/road intersection, hub -> C
};

ContactPoint find_contact_point(const MfWheelPose& pose, const contact::Ground& ground, double R0) {
  ContactPoint c;
  const Eigen::Vector3d y_C = pose.R_WC.col(1), z_C = pose.R_WC.col(2);
  // Aim along -z_C, then perpendicular to x_H in the wheel plane.
  contact::Ray ray;
  ray.origin_W = pose.p_W;
  ray.dir_W = -z_C;
  ray.t_max_m = 1.5 * R0;
  contact::RayHit hit = ground.cast_ray(ray);
  if (!hit.hit()) return c;
  Eigen::Vector3d n = hit.normal_W;
  Eigen::Vector3d x_H = y_C.cross(n);
  if (x_H.norm() < 1e-9) return c;  // wheel lying flat on the road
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
  c.found = true;
  c.rl_m = hit.t_m;
  c.n = n;
  c.x_H = x_H;
  c.d = d;
  return c;
}

}  // namespace

MfTyre::MfTyre(const MfTyreSettings& s, MfPropertyFile file)
    : s_(s), file_(std::move(file)), model_(file_.params) {
  opt_.turn_slip = s_.turn_slip;
  opt_.limits = s_.limits;
  opt_.mount = s_.mount;
}

void MfTyre::compute(const MfWheelPose& pose, const contact::Ground& ground, const MfStep& step,
                     Eval& e) const {
  const MfParams& p = model_.params();
  const double R0 = p.UNLOADED_RADIUS;
  e = Eval{};
  e.out.loaded_radius_m = R0;

  // 1. Contact point.
  const ContactPoint cp = find_contact_point(pose, ground, R0);
  if (!cp.found) return;
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const Eigen::Vector3d& n = cp.n;
  const Eigen::Vector3d& x_H = cp.x_H;
  const Eigen::Vector3d y_H = n.cross(x_H);
  const double rl = cp.rl_m;
  const Eigen::Vector3d r_HC = rl * cp.d;  // hub -> contact point
  e.out.loaded_radius_m = rl;
  e.out.p_contact_W = pose.p_W + r_HC;

  // 2. Vertical load from the deflection.
  const double gamma = std::asin(std::clamp(y_C.dot(n), -1.0, 1.0));
  const double omega = pose.omega_radps;
  const double closing = -n.dot(cp.d);
  if (!(closing > 1e-9)) return;
  const double rl_rate = n.dot(pose.v_W) / closing;
  double rho = 0.0, rho_rate = 0.0;
  if (file_.pacejka2006) {
    rho = pacejka2006_deflection_m(*file_.pacejka2006, rl, gamma);
    rho_rate = -rl_rate * std::cos(gamma);
  } else {
    rho = model_.free_radius_m(omega) - rl;
    rho_rate = -rl_rate;
  }
  if (!(rho > 0.0)) return;
  MfVerticalInput vin;
  vin.deflection_m = rho;
  vin.deflection_rate_mps = rho_rate;
  vin.Fx_N = Fx_N_;
  vin.Fy_N = Fy_N_;
  vin.gamma_rad = gamma;
  vin.omega_radps = omega;
  const double Fz = model_.vertical_force(vin).Fz_N;
  if (!(Fz > 0.0)) return;
  e.contact = true;

  // 3. Slip velocities of the contact point (it moves with the hub on the rig).
  const double vcx = pose.v_W.dot(x_H);
  const double vcy = pose.v_W.dot(y_H);
  const double Re = model_.effective_rolling_radius_m(Fz, omega);
  const TransientParams& tp = s_.transient_params;
  double psidot = 0.0;
  if (have_committed_ && step.dt_s > 0.0) psidot = (pose.yaw_rad - yaw_rad_) / step.dt_s;
  e.kin.vcx_mps = vcx;
  e.kin.vsx_mps = vcx - omega * Re;
  e.kin.vsy_mps = vcy;
  e.kin.gamma_rad = gamma;
  e.kin.phit_1pm = -psidot / std::max(std::abs(vcx), tp.v_low_mps);

  MfInput in;
  in.Fz_N = Fz;
  in.Vx_mps = vcx;
  in.omega_radps = omega;
  in.gamma_rad = gamma;
  in.phit_1pm = e.kin.phit_1pm;

  // 4. Relaxation lengths at this load and the transient slips.
  if (s_.transient) {
    const MfOutput o0 = model_.evaluate_forces(in, opt_);
    e.sigma.sigma_kappa_m = std::max(o0.sigmax_m, kSigmaFloor_m);
    e.sigma.sigma_alpha_m = std::max(o0.sigmay_m, kSigmaFloor_m);
    if (std::abs(o0.Kxk_N) > 0.0) e.sigma.kappa_slide = std::abs(o0.mux * Fz / o0.Kxk_N);
    if (std::abs(o0.Kya_Nprad) > 0.0)
      e.sigma.tan_alpha_slide = std::abs(o0.muy * Fz / o0.Kya_Nprad);
    const TransientState s0 = have_committed_ ? state_ : TransientState{};
    const ContactKinematics& k0 = have_committed_ ? kin_ : e.kin;
    const RelaxationLengths& sg0 = have_committed_ ? sigma_ : e.sigma;
    // Step 0 (the initial acceleration) and static evaluations see the state as it is.
    const bool step_on = step.dt_s > 0.0 && step.step > 0;
    e.state = step_on ? advance(s0, k0, e.kin, sg0, e.sigma, step.dt_s, tp) : s0;
    const TransientSlip ts = transient_slip(e.state, e.kin, e.sigma, o0.Kxk_N, o0.Kya_Nprad, tp);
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
  const MfOutput o = model_.evaluate_forces(in, opt_);
  const double My = file_.rolling_resistance_Nm(Fz, o.Fx_N, Re * omega, o.My_Nm);
  e.Fx_N = o.Fx_N;
  e.Fy_N = o.Fy_N;
  e.out.F_H = Eigen::Vector3d(o.Fx_N, o.Fy_N, Fz);
  e.out.M_H = Eigen::Vector3d(o.Mx_Nm, My, o.Mz_Nm);
  e.out.F_W = o.Fx_N * x_H + o.Fy_N * y_H + Fz * n;
  e.out.M_W = r_HC.cross(e.out.F_W) + o.Mx_Nm * x_H + My * y_H + o.Mz_Nm * n;
  e.out.kappa = in.kappa;
  e.out.alpha_rad = in.alpha_rad;
  e.out.in_contact = true;
}

MfTyreResult MfTyre::evaluate(const MfWheelPose& pose, const contact::Ground& ground,
                              const MfStep& step) const {
  Eval e;
  compute(pose, ground, step, e);
  return e.out;
}

void MfTyre::commit(const MfWheelPose& pose, const contact::Ground& ground, const MfStep& step) {
  Eval e;
  compute(pose, ground, step, e);
  const TransientState& s = e.state;
  if (!(std::isfinite(s.u_m) && std::isfinite(s.v_m) && std::isfinite(s.gamma_rad) &&
        std::isfinite(s.phit_1pm))) {
    std::ostringstream os;
    os << "magic_formula tyre: non-finite transient state (u = " << s.u_m << " m, v = " << s.v_m
       << " m) at step " << step.step << ", t = " << step.t_s << " s";
    throw std::runtime_error(os.str());
  }
  // Out of contact the carcass deflection springs back: the state restarts at zero.
  state_ = e.contact ? e.state : TransientState{};
  kin_ = e.kin;
  sigma_ = e.contact ? e.sigma : RelaxationLengths{};
  yaw_rad_ = pose.yaw_rad;
  Fx_N_ = e.Fx_N;
  Fy_N_ = e.Fy_N;
  have_committed_ = e.contact;
}

}  // namespace bt::mf

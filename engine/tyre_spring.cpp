#include "engine/tyre_spring.h"

#include <algorithm>
#include <cmath>

namespace bt::engine {

SpringTyreParams read_spring_tyre(SectionReader& tyre) {
  SpringTyreParams p;
  p.unloaded_radius_m = tyre.number("unloaded_radius_m", p.unloaded_radius_m, Range::positive());
  p.stiffness_Npm = tyre.number("stiffness_Npm", p.stiffness_Npm, Range::positive());
  p.damping_Nspm = tyre.number("damping_Nspm", p.damping_Nspm, Range::non_negative());
  return p;
}

void SpringTyre::evaluate(const RimState& rim, const contact::Ground& ground,
                          const StepContext& ctx, TyreOutput& out, TyreJacobian* jac) {
  (void)ctx;
  // The derivatives cost a few multiplications: always formed, kept for jacobian().
  evaluate_spring(rim, ground, out, last_jac_);
  if (jac != nullptr) *jac = last_jac_;
}

bool SpringTyre::jacobian(TyreJacobian& jac) {
  jac = last_jac_;
  return jac.valid;
}

void SpringTyre::evaluate_spring(const RimState& rim, const contact::Ground& ground,
                                 TyreOutput& out, TyreJacobian& jac) {
  const Eigen::Matrix3d R_WC = wheel_frame(rim.yaw_rad, rim.camber_rad);
  const Eigen::Vector3d x_C = R_WC.col(0), y_C = R_WC.col(1), z_C = R_WC.col(2);
  const double r0 = p_.unloaded_radius_m;

  contact::Ray ray;
  ray.origin_W = rim.p_W;
  ray.dir_W = -z_C;
  ray.t_max_m = r0;
  const contact::RayHit hit = ground.cast_ray(ray);

  out = TyreOutput{};
  out.loaded_radius_m = r0;
  jac = TyreJacobian{};
  jac.valid = true;

  // TYDEX W axes from the ground normal (level ground when out of contact).
  const Eigen::Vector3d n = hit.hit() ? hit.normal_W : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d x_H = y_C.cross(n);
  if (x_H.norm() < 1e-12) x_H = x_C;  // wheel lying flat: any in-plane axis
  x_H.normalize();
  const Eigen::Vector3d y_H = n.cross(x_H);

  // Kinematic slip for the outputs (the spring tyre makes no force from it).
  const double Vx = rim.v_W.dot(x_H);
  const double Vy = rim.v_W.dot(y_H);
  const double t = hit.hit() ? hit.t_m : r0;
  out.loaded_radius_m = t;
  const double Vr = rim.omega_radps * t;  // circumferential speed at the contact point
  if (std::abs(Vx) > 1e-9 || std::abs(Vr) > 1e-9) {
    out.slip = (Vr - Vx) / std::max(std::abs(Vx), 1e-3);
  }
  if (std::abs(Vx) > 1e-9) out.slip_angle_rad = std::atan2(-Vy, std::abs(Vx));
  out.p_contact_W = rim.p_W + t * ray.dir_W;

  if (!hit.hit()) return;
  // Penetration along the ray and its rate. For locally flat ground the ray length is
  // t = (n.p - offset) / (n.z_C), so d(delta)/dt = -(n.v) / (n.z_C).
  const double closing = n.dot(z_C);
  if (!(closing > 1e-9)) return;  // ray parallel to the ground: no contact
  const double delta = r0 - t;
  const double delta_rate = -n.dot(rim.v_W) / closing;
  out.in_contact = delta > 0.0;
  const double raw = p_.stiffness_Npm * delta + p_.damping_Nspm * delta_rate;
  if (!(raw > 0.0) || !out.in_contact) return;  // the ground cannot pull

  const double Fz = raw;
  out.F_H = Eigen::Vector3d(0.0, 0.0, Fz);
  out.F_W = Fz * n;
  // Force at the contact point, moved to the hub: M = (p_c - p) x F.
  out.M_W = (t * ray.dir_W).cross(out.F_W);

  // Q = (F_x, F_y, F_z, T_spin), T_spin = M_W . y_C = -F_z t (n . x_C).
  const double a = n.dot(x_C);
  const double k = p_.stiffness_Npm, c = p_.damping_Nspm;
  jac.dQ_dq.topLeftCorner<3, 3>() = -(k / closing) * n * n.transpose();
  jac.dQ_dv.topLeftCorner<3, 3>() = -(c / closing) * n * n.transpose();
  jac.dQ_dq.block<1, 3>(3, 0) = ((a / closing) * (k * t - Fz)) * n.transpose();
  jac.dQ_dv.block<1, 3>(3, 0) = ((a * t * c) / closing) * n.transpose();
}

}  // namespace bt::engine

#include "engine/rig.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace bt::engine {

ScenarioKind parse_kind(const std::string& s) {
  if (s == "pull") return ScenarioKind::pull;
  if (s == "spin_up") return ScenarioKind::spin_up;
  return ScenarioKind::drop;
}

const char* kind_name(ScenarioKind k) {
  switch (k) {
    case ScenarioKind::pull:
      return "pull";
    case ScenarioKind::spin_up:
      return "spin_up";
    default:
      return "drop";
  }
}

namespace {

const char* motion_name(Motion m) {
  switch (m) {
    case Motion::free:
      return "free";
    case Motion::rate:
      return "rate";
    case Motion::ramp:
      return "ramp";
    case Motion::table:
      return "table";
    default:
      return "fixed";
  }
}

Motion parse_motion(const std::string& s) {
  if (s == "free") return Motion::free;
  if (s == "rate") return Motion::rate;
  if (s == "ramp") return Motion::ramp;
  if (s == "table") return Motion::table;
  return Motion::fixed;
}

// The rig of each scenario kind (thesis §3.3): drop = free vertical fall onto the
// ground, spin fixed; pull (scenario A) = towed at 0.5 m/s, non-rotating at the start,
// spin free; spin_up (scenario B) = spin rate ramped up to 0.5/0.295 rad/s, forward
// motion free.
std::array<CoordinateMotion, 4> kind_defaults(ScenarioKind kind) {
  std::array<CoordinateMotion, 4> q{};
  for (auto& c : q) c.motion = Motion::fixed;
  q[2].motion = Motion::free;
  q[2].initial = 0.35;  // (m) thesis drop height of the hub
  if (kind == ScenarioKind::pull) {
    q[0].motion = Motion::rate;
    q[0].rate = 0.5;
    q[3].motion = Motion::free;
  } else if (kind == ScenarioKind::spin_up) {
    q[0].motion = Motion::free;
    q[3].motion = Motion::ramp;
    q[3].rate = 0.5 / 0.295;
    q[3].ramp_duration_s = 0.5;
  }
  return q;
}

CoordinateMotion read_coordinate(SectionReader& s, const CoordinateMotion& kind_default,
                                 bool angular) {
  CoordinateMotion def = kind_default;
  CoordinateMotion c;
  c.motion = parse_motion(
      s.string("motion", motion_name(def.motion), {"free", "fixed", "rate", "ramp", "table"}));
  if (c.motion != def.motion) {
    // Another motion law than the kind's: its rate and ramp defaults do not carry over.
    const double initial = def.initial;
    def = CoordinateMotion{};
    def.initial = initial;
  }
  const std::string unit_q = angular ? "_rad" : "_m";
  const std::string unit_v = angular ? "_radps" : "_mps";
  const std::string k_initial = "initial" + unit_q;
  const std::string k_rate = (angular ? "rate" : "velocity") + unit_v;
  const std::string k_from = "ramp_from" + unit_v;
  c.initial = s.number(k_initial, def.initial);
  const std::string k_rates = (angular ? "rates" : "velocities") + unit_v;
  c.table_t_s = s.number_list("times_s", 2);
  c.table_rate = s.number_list(k_rates, 2);
  if (c.motion == Motion::table) {
    if (c.table_t_s.empty()) s.fail("times_s", "is required with motion = \"table\"");
    if (c.table_rate.empty()) s.fail(k_rates, "is required with motion = \"table\"");
    if (c.table_rate.size() != c.table_t_s.size()) {
      s.fail(k_rates, "must have as many values as times_s (" + std::to_string(c.table_t_s.size()) +
                          "), has " + std::to_string(c.table_rate.size()));
    }
    if (c.table_t_s.front() < 0.0) s.fail("times_s", "must start at t >= 0");
    for (std::size_t k = 1; k < c.table_t_s.size(); ++k) {
      if (!(c.table_t_s[k] > c.table_t_s[k - 1])) {
        s.fail("times_s", "must be strictly increasing (element " + std::to_string(k) + ")");
      }
    }
    if (s.has(k_rate)) s.fail(k_rate, "is not used with motion = \"table\" (use " + k_rates + ")");
    c.integrate_table();
  } else {
    if (!c.table_t_s.empty()) s.fail("times_s", "is only used with motion = \"table\"");
    if (!c.table_rate.empty()) s.fail(k_rates, "is only used with motion = \"table\"");
  }
  c.rate = c.motion == Motion::table ? 0.0 : s.number(k_rate, def.rate);
  c.ramp_from = s.number(k_from, def.ramp_from);
  c.ramp_start_s = s.number("ramp_start_s", def.ramp_start_s, Range::non_negative());
  c.ramp_duration_s = s.number("ramp_duration_s", def.ramp_duration_s, Range::non_negative());
  if (c.motion == Motion::fixed && c.rate != 0.0) {
    s.fail(k_rate, "must be 0 with motion = \"fixed\" (use motion = \"rate\" or \"free\")");
  }
  if (c.motion != Motion::ramp) {
    if (c.ramp_from != 0.0) s.fail(k_from, "is only used with motion = \"ramp\"");
    if (c.ramp_start_s != 0.0) s.fail("ramp_start_s", "is only used with motion = \"ramp\"");
    if (c.ramp_duration_s != 0.0) s.fail("ramp_duration_s", "is only used with motion = \"ramp\"");
  }
  s.finish();
  return c;
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace

void CoordinateMotion::integrate_table() {
  const std::size_t n = table_t_s.size();
  table_q.assign(n, 0.0);
  if (n == 0) return;
  table_q[0] = table_rate[0] * table_t_s[0];
  for (std::size_t k = 1; k < n; ++k) {
    table_q[k] = table_q[k - 1] +
                 0.5 * (table_rate[k - 1] + table_rate[k]) * (table_t_s[k] - table_t_s[k - 1]);
  }
}

namespace {

// Index k of the table segment [t_k, t_k+1] holding t, for t inside the table.
std::size_t table_segment(const std::vector<double>& t_s, double t) {
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const auto k = static_cast<std::size_t>(it - t_s.begin());
  return std::min(k == 0 ? 0 : k - 1, t_s.size() - 2);
}

}  // namespace

double CoordinateMotion::velocity(double t) const {
  switch (motion) {
    case Motion::table: {
      if (t <= table_t_s.front()) return table_rate.front();
      if (t >= table_t_s.back()) return table_rate.back();
      const std::size_t k = table_segment(table_t_s, t);
      const double u = (t - table_t_s[k]) / (table_t_s[k + 1] - table_t_s[k]);
      return table_rate[k] + u * (table_rate[k + 1] - table_rate[k]);
    }
    case Motion::fixed:
      return 0.0;
    case Motion::rate:
    case Motion::free:
      return rate;
    case Motion::ramp:
      if (t <= ramp_start_s) return ramp_from;
      if (t >= ramp_start_s + ramp_duration_s) return rate;
      return ramp_from + (rate - ramp_from) * (t - ramp_start_s) / ramp_duration_s;
  }
  return 0.0;
}

double CoordinateMotion::position(double t) const {
  switch (motion) {
    case Motion::table: {
      if (t <= table_t_s.front()) return initial + table_rate.front() * t;
      if (t >= table_t_s.back()) {
        return initial + table_q.back() + table_rate.back() * (t - table_t_s.back());
      }
      const std::size_t k = table_segment(table_t_s, t);
      const double s = t - table_t_s[k];
      const double a = (table_rate[k + 1] - table_rate[k]) / (table_t_s[k + 1] - table_t_s[k]);
      return initial + table_q[k] + table_rate[k] * s + 0.5 * a * s * s;
    }
    case Motion::fixed:
    case Motion::free:
      return initial;
    case Motion::rate:
      return initial + rate * t;
    case Motion::ramp: {
      const double ts = ramp_start_s, T = ramp_duration_s;
      if (t <= ts) return initial + ramp_from * t;
      if (t <= ts + T) {
        const double s = t - ts;
        return initial + ramp_from * t + 0.5 * (rate - ramp_from) * s * s / T;
      }
      return initial + ramp_from * ts + 0.5 * (ramp_from + rate) * T + rate * (t - ts - T);
    }
  }
  return initial;
}

double CoordinateMotion::acceleration(double t) const {
  if (motion == Motion::table) {
    // Between knots; at a knot the one-sided value of the segment that starts there.
    if (t < table_t_s.front() || t >= table_t_s.back()) return 0.0;
    const std::size_t k = table_segment(table_t_s, t);
    return (table_rate[k + 1] - table_rate[k]) / (table_t_s[k + 1] - table_t_s[k]);
  }
  if (motion != Motion::ramp || ramp_duration_s <= 0.0) return 0.0;
  if (t <= ramp_start_s || t >= ramp_start_s + ramp_duration_s) return 0.0;
  return (rate - ramp_from) / ramp_duration_s;
}

double RigParams::yaw_at(double t) const {
  if (yaw_table_t_s.empty()) return yaw_rad;
  if (t <= yaw_table_t_s.front()) return yaw_table_rad.front();
  if (t >= yaw_table_t_s.back()) return yaw_table_rad.back();
  const std::size_t k = table_segment(yaw_table_t_s, t);
  const double u = (t - yaw_table_t_s[k]) / (yaw_table_t_s[k + 1] - yaw_table_t_s[k]);
  return yaw_table_rad[k] + u * (yaw_table_rad[k + 1] - yaw_table_rad[k]);
}

RigParams read_rig(SectionReader& rig, ScenarioKind kind) {
  RigParams p;
  p.mass_kg = rig.number("mass_kg", p.mass_kg, Range::positive());
  p.spin_inertia_kgm2 = rig.number("spin_inertia_kgm2", p.spin_inertia_kgm2, Range::positive());
  p.gravity_mps2 = rig.number("gravity_mps2", p.gravity_mps2, Range::non_negative());
  p.extra_load_N = rig.number("extra_load_N", p.extra_load_N);
  p.drive_torque_Nm = rig.number("drive_torque_Nm", p.drive_torque_Nm);
  p.yaw_rad = kDeg * rig.number("yaw_deg", 0.0, Range::closed(-90.0, 90.0));
  p.camber_rad = kDeg * rig.number("camber_deg", 0.0, Range::closed(-45.0, 45.0));
  {
    // [rig.yaw] times_s, angles_deg: the heading as a table of time (steering input).
    SectionReader ys = rig.section("yaw");
    p.yaw_table_t_s = ys.number_list("times_s", 2);
    const std::vector<double> deg = ys.number_list("angles_deg", 2);
    if (p.yaw_table_t_s.empty() != deg.empty()) {
      ys.fail(deg.empty() ? "angles_deg" : "times_s",
              "is required: the yaw table needs both "
              "times_s and angles_deg");
    }
    if (!deg.empty()) {
      if (rig.has("yaw_deg")) rig.fail("yaw_deg", "is not used with a [rig.yaw] table");
      if (deg.size() != p.yaw_table_t_s.size()) {
        ys.fail("angles_deg", "must have as many values as times_s (" +
                                  std::to_string(p.yaw_table_t_s.size()) + "), has " +
                                  std::to_string(deg.size()));
      }
      if (p.yaw_table_t_s.front() < 0.0) ys.fail("times_s", "must start at t >= 0");
      for (std::size_t k = 1; k < p.yaw_table_t_s.size(); ++k) {
        if (!(p.yaw_table_t_s[k] > p.yaw_table_t_s[k - 1])) {
          ys.fail("times_s", "must be strictly increasing (element " + std::to_string(k) + ")");
        }
      }
      for (std::size_t k = 0; k < deg.size(); ++k) {
        if (!(std::abs(deg[k]) <= 90.0)) {
          ys.fail("angles_deg", "element " + std::to_string(k) + " must be in [-90, 90]");
        }
        p.yaw_table_rad.push_back(kDeg * deg[k]);
      }
      p.yaw_rad = p.yaw_table_rad.front();
    }
    ys.finish();
  }
  p.settle = rig.boolean("settle", kind != ScenarioKind::drop);
  const auto defaults = kind_defaults(kind);
  for (int i = 0; i < 4; ++i) {
    SectionReader s = rig.section(kCoordinateNames[i]);
    p.q[i] = read_coordinate(s, defaults[i], i == 3);
  }
  if (p.settle && p.q[2].motion != Motion::free) {
    rig.fail("settle", "needs rig.z.motion = \"free\"");
  }
  if (p.settle && !(p.mass_kg * p.gravity_mps2 + p.extra_load_N > 0.0)) {
    rig.fail("settle", "needs a downward load (mass_kg * gravity_mps2 + extra_load_N > 0)");
  }
  rig.finish();
  return p;
}

Rig::Rig(const RigParams& p, TyreModel& tyre, const contact::Ground& ground)
    : p_(p), tyre_(tyre), ground_(ground) {
  for (int i = 0; i < 4; ++i) {
    if (p_.q[i].motion == Motion::free) free_[i] = n_free_++;
  }
  z0_ = p_.q[2].initial;
}

Eigen::MatrixXd Rig::mass_matrix() const {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n_free_, n_free_);
  for (int i = 0; i < 4; ++i) {
    if (free_[i] >= 0) M(free_[i], free_[i]) = i == 3 ? p_.spin_inertia_kgm2 : p_.mass_kg;
  }
  return M;
}

Eigen::VectorXd Rig::initial_q() const {
  Eigen::VectorXd q(n_free_);
  for (int i = 0; i < 4; ++i) {
    if (free_[i] >= 0) q[free_[i]] = i == 2 ? z0_ : p_.q[i].initial;
  }
  return q;
}

Eigen::VectorXd Rig::initial_v() const {
  Eigen::VectorXd v(n_free_);
  for (int i = 0; i < 4; ++i) {
    if (free_[i] >= 0) v[free_[i]] = p_.q[i].rate;
  }
  return v;
}

RimState Rig::rim_state(double t, const Eigen::VectorXd& qf, const Eigen::VectorXd& vf) const {
  double q[4], v[4];
  for (int i = 0; i < 4; ++i) {
    if (free_[i] >= 0) {
      q[i] = qf[free_[i]];
      v[i] = vf[free_[i]];
    } else {
      q[i] = p_.q[i].position(t);
      v[i] = p_.q[i].velocity(t);
    }
  }
  RimState r;
  r.p_W = Eigen::Vector3d(q[0], q[1], q[2]);
  r.v_W = Eigen::Vector3d(v[0], v[1], v[2]);
  r.phi_rad = q[3];
  r.omega_radps = v[3];
  r.yaw_rad = p_.yaw_at(t);
  r.camber_rad = p_.camber_rad;
  return r;
}

void Rig::force(double t, const Eigen::VectorXd& qf, const Eigen::VectorXd& vf,
                Eigen::VectorXd& Q) {
  rim_ = rim_state(t, qf, vf);
  StepContext ctx;
  ctx.t_s = t;
  ctx.dt_s = dt_s_;
  ctx.step = step_;
  const auto t0 = std::chrono::steady_clock::now();
  tyre_.evaluate(rim_, ground_, ctx, out_, nullptr);
  counters_.tyre_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++counters_.tyre_evaluations;

  // Generalized forces on (x, y, z, phi): the tyre wrench plus the applied loads.
  const Eigen::Vector3d y_C = wheel_frame(rim_.yaw_rad, rim_.camber_rad).col(1);
  const double Qfull[4] = {out_.F_W.x(), out_.F_W.y(),
                           out_.F_W.z() - p_.mass_kg * p_.gravity_mps2 - p_.extra_load_N,
                           out_.M_W.dot(y_C) + p_.drive_torque_Nm};
  for (int i = 0; i < 4; ++i) {
    if (free_[i] >= 0) Q[free_[i]] = Qfull[i];
  }
}

bool Rig::jacobian(Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dv) {
  if (p_.finite_difference_jacobian) return false;
  const auto t0 = std::chrono::steady_clock::now();
  const bool valid = tyre_.jacobian(jac_) && jac_.valid;
  counters_.tyre_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!valid) return false;
  ++counters_.tyre_jacobians;
  for (int i = 0; i < 4; ++i) {
    if (free_[i] < 0) continue;
    for (int j = 0; j < 4; ++j) {
      if (free_[j] < 0) continue;
      dQ_dq(free_[i], free_[j]) = jac_.dQ_dq(i, j);
      dQ_dv(free_[i], free_[j]) = jac_.dQ_dv(i, j);
    }
  }
  return true;
}

void Rig::force_scale(Eigen::VectorXd& scale) {
  // The largest force in the wheel's balance: the applied vertical load or the tyre's
  // largest force component (the wheel load when z is prescribed); times the lever
  // from hub to contact for the spin torque.
  const double F_ref = std::max(std::abs(p_.mass_kg * p_.gravity_mps2 + p_.extra_load_N),
                                out_.F_W.cwiseAbs().maxCoeff());
  for (int i = 0; i < 4; ++i) {
    if (free_[i] >= 0) scale[free_[i]] = i == 3 ? F_ref * out_.loaded_radius_m : F_ref;
  }
}

double Rig::static_height() {
  if (free_[2] < 0) throw std::runtime_error("settle: z is not free");
  const double W = p_.mass_kg * p_.gravity_mps2 + p_.extra_load_N;
  Eigen::VectorXd q = initial_q(), v = Eigen::VectorXd::Zero(n_free_), Q(n_free_);
  auto excess = [&](double z) {
    q[free_[2]] = z;
    set_step(0, 0.0);  // a static evaluation
    force(0.0, q, v, Q);
    return out_.F_W.z() - W;
  };
  double hi = p_.q[2].initial;
  double step = 1e-3;
  int k = 0;
  for (; excess(hi) >= 0.0 && k < 40; ++k, step *= 2.0) hi += step;
  if (k == 40) throw std::runtime_error("settle: the tyre carries the load at any height");
  double lo = hi;
  step = 1e-3;
  for (k = 0; excess(lo) < 0.0 && k < 40; ++k, step *= 2.0) lo -= step;
  if (k == 40) {
    throw std::runtime_error("settle: no hub height where the tyre carries the load");
  }
  // Bisection: robust for any monotone vertical force, including the beam tyre's.
  for (k = 0; k < 200 && hi - lo > 1e-13 * (1.0 + std::abs(hi)); ++k) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) >= 0.0 ? lo : hi) = mid;
  }
  z0_ = 0.5 * (lo + hi);
  return z0_;
}

}  // namespace bt::engine

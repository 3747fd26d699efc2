// The test rig: the rim's generalized coordinates q = (x, y, z, phi), each free (moved
// by Newmark from the loads on it) or prescribed (a motion law of time). Yaw and
// camber are prescribed orientations. The rig is the NewmarkProblem of the free
// coordinates: it fills in the prescribed ones, asks the tyre for its wrench and adds
// the applied loads (gravity, an extra vertical load, a drive/brake torque).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "contact/ground.h"
#include "engine/scenario_reader.h"
#include "engine/tyre_model.h"
#include "integrators/newmark.h"

namespace bt::engine {

enum class ScenarioKind { drop, pull, spin_up };
ScenarioKind parse_kind(const std::string& s);
const char* kind_name(ScenarioKind k);

enum class Motion { free, fixed, rate, ramp, table };

// Motion law of one coordinate. Units: m and m/s for x, y, z; rad and rad/s for phi.
struct CoordinateMotion {
  Motion motion = Motion::fixed;
  double initial = 0.0;        // q(0)
  double rate = 0.0;           // free: initial rate; rate: the rate; ramp: final rate
  double ramp_from = 0.0;      // ramp: rate before the ramp starts
  double ramp_start_s = 0.0;   // (s) ramp: time the rate starts to change
  double ramp_duration_s = 0;  // (s) ramp: time over which it changes linearly
  // table: the rate is piecewise linear through (table_t_s[k], table_rate[k]), constant
  // outside the first and last knot; the position is its exact integral from 0.
  std::vector<double> table_t_s;
  std::vector<double> table_rate;
  std::vector<double> table_q;  // integral of the rate from 0 to table_t_s[k] (derived)

  // Fills table_q from table_t_s and table_rate (called once, after reading).
  void integrate_table();

  // Prescribed position and rate at time t (for `free`: the initial values).
  double position(double t_s) const;
  double velocity(double t_s) const;
  double acceleration(double t_s) const;
};

struct RigParams {
  double mass_kg = 25.0;           // (kg) carried by free x, y, z
  double spin_inertia_kgm2 = 1.0;  // (kg m^2) about the spin axis, for free phi
  double gravity_mps2 = 9.81;      // (m/s^2) along -z
  double extra_load_N = 0.0;       // (N) constant extra downward load on the hub
  double drive_torque_Nm = 0.0;    // (N m) about the spin axis; > 0 drives forward
  double yaw_rad = 0.0;            // (rad) prescribed heading of the wheel plane
  // [rig.yaw] table: heading piecewise linear through (yaw_table_t_s[k],
  // yaw_table_rad[k]), held outside the first and last knot (a steering input). Empty:
  // the constant yaw_rad.
  std::vector<double> yaw_table_t_s;
  std::vector<double> yaw_table_rad;
  double yaw_at(double t_s) const;
  double camber_rad = 0.0;                  // (rad) prescribed inclination
  bool settle = false;                      // start z at static equilibrium under the weight
  std::array<CoordinateMotion, 4> q;        // x, y, z, phi
  bool finite_difference_jacobian = false;  // ignore the tyre's analytic Jacobian
};

inline constexpr std::array<const char*, 4> kCoordinateNames = {"x", "y", "z", "phi"};

// Reads [rig] with defaults that depend on the scenario kind.
RigParams read_rig(SectionReader& rig, ScenarioKind kind);

// Tyre work of the rig's Newton iterations (evaluations, FD ones included; analytic
// Jacobians) and the wall time spent inside the tyre model.
struct RigCounters {
  long tyre_evaluations = 0;
  long tyre_jacobians = 0;  // analytic Jacobians the tyre computed
  double tyre_seconds = 0.0;
};

class Rig final : public integrators::NewmarkProblem {
 public:
  Rig(const RigParams& p, TyreModel& tyre, const contact::Ground& ground);

  // Free coordinates, in the order x, y, z, phi (only those with motion = free).
  int free_count() const { return n_free_; }
  const std::array<int, 4>& free_index() const { return free_; }
  Eigen::MatrixXd mass_matrix() const;
  // Initial free q and v (after settling, if asked for).
  Eigen::VectorXd initial_q() const;
  Eigen::VectorXd initial_v() const;

  // Finds the hub height where the tyre's vertical force carries the weight and the
  // extra load, from a static evaluation (zero velocity). Throws std::runtime_error
  // if no such height exists.
  double static_height();

  void force(double t, const Eigen::VectorXd& qf, const Eigen::VectorXd& vf,
             Eigen::VectorXd& Q) override;
  // The tyre's Jacobian at the last force() call's state (false: finite differences,
  // also when the scenario asks for them).
  bool jacobian(Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dv) override;
  void force_scale(Eigen::VectorXd& scale) override;

  // Rim state built from free values and the motion laws at time t.
  RimState rim_state(double t, const Eigen::VectorXd& qf, const Eigen::VectorXd& vf) const;
  // The state and tyre output of the last force() call (the accepted one after a step).
  const RimState& last_rim() const { return rim_; }
  // Replaces the rim state (not the tyre output) by the accepted free state, after the
  // tyre committed its last evaluation (a linear step accepted without evaluating).
  void report_state(double t, const Eigen::VectorXd& qf, const Eigen::VectorXd& vf) {
    rim_ = rim_state(t, qf, vf);
  }
  const TyreOutput& last_output() const { return out_; }
  void set_step(long step, double dt_s) {
    step_ = step;
    dt_s_ = dt_s;
  }
  const RigCounters& counters() const { return counters_; }
  const RigParams& params() const { return p_; }

 private:
  RigParams p_;
  TyreModel& tyre_;
  const contact::Ground& ground_;
  int n_free_ = 0;
  std::array<int, 4> free_{{-1, -1, -1, -1}};  // position in the free vector, or -1
  double z0_ = 0.0;                            // initial z (settled or given)
  long step_ = 0;
  double dt_s_ = 0.0;
  RimState rim_;
  TyreOutput out_;
  TyreJacobian jac_;
  RigCounters counters_;
};

}  // namespace bt::engine

// The Magic Formula tyre on a rig: one contact point found by a ray down the wheel
// plane, the MF vertical law, the contact-point slip kinematics, the single contact
// point transient model and the steady-state combined-slip MF. The engine's
// "magic_formula" tyre (engine/tyre_mf.h) is a thin adapter around it.
//
// One evaluation (TYDEX W at the contact point):
//   1. contact: a ray from the hub along the wheel plane toward the road (first along
//      -z_C, then re-aimed perpendicular to the wheel-plane/road intersection x_H found
//      from the hit normal) gives the contact point C and the loaded radius r_l;
//   2. vertical: deflection rho = R_Omega - r_l (.tir) or the crown-contour deflection
//      of A.5.61 (.tire) -> F_z from the MF vertical law (MfModel::vertical_force) with
//      the file's (or the scenario's) vertical damping on d(rho)/dt;
//   3. slip: V_cx, V_cy of the contact point along x_H, y_H; V_sx = V_cx - Omega R_e with
//      the MF effective rolling radius; inclination gamma = asin(y_C . n); turn slip
//      -psi_dot / V_cx from the change of yaw;
//   4. transient (default): the single contact point model (transient.h) advanced over
//      the step from the committed state with RK4, relaxation lengths from the MF at
//      the current load; else the kinematic slips;
//   5. forces: steady-state combined-slip MF with kappa', alpha', gamma', phi' ->
//      F_x, F_y, M_x, M_y, M_z in TYDEX W, then the wrench at the hub.
// The transient state is committed only in commit(); evaluate() may be called any
// number of times with trial states.
#pragma once

#include <Eigen/Core>

#include "contact/ground.h"
#include "magicformula/mf_model.h"
#include "magicformula/mf_property_file.h"
#include "magicformula/transient.h"

namespace bt::mf {

struct MfTyreSettings {
  bool transient = true;   // single contact point model; false: steady state
  bool turn_slip = false;  // evaluate the turn-slip zeta factors
  bool limits = true;      // the file's [*_RANGE] limits and E <= 1
  MfOptions::Mount mount = MfOptions::Mount::as_file;
  TransientParams transient_params;  // low-speed damping and deflection limits
};

// The wheel as the rig moves it.
struct MfWheelPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       // (m) hub centre
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();       // (m/s) hub velocity
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();  // wheel frame x_C, y_C, z_C
  double omega_radps = 0.0;                            // (rad/s) spin rate about y_C
  double yaw_rad = 0.0;                                // (rad) heading (turn slip)
};

struct MfStep {
  double t_s = 0.0;   // (s) time of the state evaluated
  double dt_s = 0.0;  // (s) step; 0 for a static evaluation
  long step = 0;      // index of the step being computed
};

struct MfTyreResult {
  Eigen::Vector3d F_W = Eigen::Vector3d::Zero();  // (N) wrench at the hub, world axes
  Eigen::Vector3d M_W = Eigen::Vector3d::Zero();  // (N m)
  Eigen::Vector3d F_H = Eigen::Vector3d::Zero();  // (N) TYDEX W at the contact point
  Eigen::Vector3d M_H = Eigen::Vector3d::Zero();  // (N m)
  Eigen::Vector3d p_contact_W = Eigen::Vector3d::Zero();
  double kappa = 0.0;            // (-) slip the MF saw (transient kappa' when on)
  double alpha_rad = 0.0;        // (rad) slip angle the MF saw
  double loaded_radius_m = 0.0;  // (m)
  bool in_contact = false;
};

class MfTyre {
 public:
  // file.params.VERTICAL_DAMPING is the damping used on d(rho)/dt.
  MfTyre(const MfTyreSettings& s, MfPropertyFile file);

  MfTyreResult evaluate(const MfWheelPose& pose, const contact::Ground& ground,
                        const MfStep& step) const;
  // Accepts the step ending at `pose` and keeps its transient state; throws
  // std::runtime_error naming step and time when that state is not finite.
  void commit(const MfWheelPose& pose, const contact::Ground& ground, const MfStep& step);

  const MfModel& model() const { return model_; }
  const MfTyreSettings& settings() const { return s_; }
  const MfPropertyFile& file() const { return file_; }
  const TransientState& transient_state() const { return state_; }

 private:
  // Everything one evaluation computes; commit() keeps the parts that are history.
  struct Eval {
    MfTyreResult out;
    bool contact = false;
    ContactKinematics kin;
    RelaxationLengths sigma;
    TransientState state;  // trial state at the end of the step
    double Fx_N = 0.0, Fy_N = 0.0;
  };
  void compute(const MfWheelPose& pose, const contact::Ground& ground, const MfStep& step,
               Eval& e) const;

  MfTyreSettings s_;
  MfPropertyFile file_;
  MfModel model_;
  MfOptions opt_;

  // Committed history.
  bool have_committed_ = false;
  TransientState state_;
  ContactKinematics kin_;
  RelaxationLengths sigma_;
  double yaw_rad_ = 0.0;
  double Fx_N_ = 0.0, Fy_N_ = 0.0;  // last forces, for the Fz coupling terms
};

}  // namespace bt::mf

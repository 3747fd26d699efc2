// The one interface through which the rig talks to a tyre model (the idea of the
// Standard Tyre Interface, thesis §2.2.4). The spring tyre, the beam tyre and the
// Magic Formula tyre each sit behind it through a small adapter in engine/, so the
// tyre libraries themselves do not depend on engine/.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products of frame vectors
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "contact/ground.h"

namespace bt::engine {

// Rim state as the rig sees it. Generalized coordinates q = (x, y, z, phi): hub
// centre in world (ISO 8855: x forward, y left, z up) and spin angle about the wheel
// axis. Yaw and camber are prescribed orientations.
struct RimState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // (m) hub centre
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // (m/s) hub velocity
  double phi_rad = 0.0;                           // (rad) spin angle
  double omega_radps = 0.0;  // (rad/s) spin rate; > 0 rolls forward along the heading
  double yaw_rad = 0.0;      // (rad) heading of the wheel plane about world z
  double camber_rad = 0.0;   // (rad) inclination, right-handed about the heading
};

// Wheel frame of the rim (TYDEX C axes, without spin): columns are x_C (forward, in
// the wheel plane, horizontal), y_C (spin axis, left), z_C = x_C × y_C.
// Camber is a right-handed rotation of the wheel about x_C: positive camber moves the
// wheel top toward -y (the sign of the inclination angle gamma in TYDEX W / MF-Tyre).
Eigen::Matrix3d wheel_frame(double yaw_rad, double camber_rad);

// Per-step constants for the tyre (Box2D's step context idea).
struct StepContext {
  double t_s = 0.0;   // (s) time of the state being evaluated (t_{n+1})
  double dt_s = 0.0;  // (s) step size; 0 for a static evaluation
  long step = 0;      // index of the step being computed (n+1)
};

// What the tyre returns for one evaluation.
struct TyreOutput {
  // Wrench on the rim, acting at the hub centre, world axes.
  Eigen::Vector3d F_W = Eigen::Vector3d::Zero();  // (N)
  Eigen::Vector3d M_W = Eigen::Vector3d::Zero();  // (N m)
  // The same load expressed in TYDEX W at the contact point (x along the
  // wheel-plane/road intersection, z along the road normal). F_H.z() > 0 is the
  // vertical load. M_H.z() is the self-aligning moment.
  Eigen::Vector3d F_H = Eigen::Vector3d::Zero();          // (N)
  Eigen::Vector3d M_H = Eigen::Vector3d::Zero();          // (N m)
  Eigen::Vector3d p_contact_W = Eigen::Vector3d::Zero();  // (m) contact point
  double slip = 0.0;             // longitudinal slip as the model defines it (-)
  double slip_angle_rad = 0.0;   // (rad)
  double loaded_radius_m = 0.0;  // (m) hub centre to contact point
  bool in_contact = false;
  // On deformable soil: normal-force weighted mean sinkage of the contact below the
  // undisturbed surface (m); 0 on rigid ground.
  double sinkage_m = 0.0;
};

// Derivatives of the generalized tyre forces Q = (F_x, F_y, F_z, T_spin) on the rim
// (world force components and torque about the spin axis) with respect to the
// generalized coordinates q = (x, y, z, phi) and velocities. Used by the Newton
// iterations of the implicit integrator; a model that cannot form it leaves
// valid = false and the rig falls back to finite differences.
struct TyreJacobian {
  Eigen::Matrix4d dQ_dq = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d dQ_dv = Eigen::Matrix4d::Zero();
  bool valid = false;
};

// The whole net's state at one step, for OUT/vtk/tyre_NNNNNN.vtp (float: display).
// Element e = i n_lat + j sits at column i (around), layer j (across).
struct ElementFields {
  int n_circ = 0, n_lat = 0;
  std::vector<float> tip_W;              // (m) deformed tip, 3 per element
  std::vector<float> u_W;                // (m) displacement vector, world, 3 per element
  std::vector<float> F_W;                // (N) ground force, world, 3 per element
  std::vector<float> pressure_Pa;        // normal reaction over the element's footprint
  std::vector<std::uint8_t> in_contact;  // 0 / 1
  // Further per-element scalars written as point data under their names (units in
  // the name), e.g. a deformable ground's sinkage_m.
  std::vector<std::pair<std::string, std::vector<float>>> extra;
};

// Optional per-element results (the beam tyre): CSV rows for engine's elements.csv.
class ElementRows {
 public:
  virtual ~ElementRows() = default;
  // Fills f (resized to the net) with the state of the last committed step.
  virtual void fill_fields(ElementFields& f) const = 0;
  // Column names with units, comma-separated, no newline.
  virtual std::string csv_header() const = 0;
  // Appends one line per element (or per contact element) for the last committed step.
  virtual void append_csv_rows(std::string& buf, long step, double t_s,
                               bool contact_only) const = 0;
};

class TyreModel {
 public:
  virtual ~TyreModel() = default;

  virtual std::string name() const = 0;

  // Loads on the rim for the given state. May be called several times per step
  // (Newton iterations) with trial states: it must not change committed history.
  // `jac` may be null; when non-null the model may fill it (a one-off evaluation with
  // its derivatives; Newton asks for them separately through jacobian()).
  virtual void evaluate(const RimState& rim, const contact::Ground& ground, const StepContext& ctx,
                        TyreOutput& out, TyreJacobian* jac) = 0;

  // Derivatives at the state of the last evaluate(), without evaluating again. Returns
  // false (and leaves jac invalid) for a model that cannot form them.
  virtual bool jacobian(TyreJacobian& jac) {
    jac = TyreJacobian{};
    return false;
  }

  // The step ending at `rim` was accepted: commit history (stick points, transient
  // slip states, damper states). Called once per step after the last evaluate().
  virtual void commit(const RimState& rim, const contact::Ground& ground, const StepContext& ctx) {
    (void)rim;
    (void)ground;
    (void)ctx;
  }

  // Per-element rows, or null for models without elements.
  virtual const ElementRows* element_rows() const { return nullptr; }

  // Wall time per internal stage of the model (name, seconds), summed over every
  // evaluation since construction; empty for models without stages.
  virtual std::vector<std::pair<std::string, double>> stage_seconds() const { return {}; }

  // Coefficients of the model's property file left at their defaults ("[SECTION] KEY =
  // value", for run.json); empty for models without a property file.
  virtual std::vector<std::string> defaulted_coefficients() const { return {}; }
};

}  // namespace bt::engine

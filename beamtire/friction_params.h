// Parameters of the beam tyre's friction laws and the factory that builds them behind
// TangentialLaw (tangential_law.h). The laws (docs/friction.md):
//
//  - kinematic:  the thesis's law (eqs 3.19-3.22). The wheel's slip s gives every
//                contact element the same prescribed circumferential displacement
//                u_theta = -r_ref kappa_c mu kappa (and the lateral analogue
//                u_z = -r_ref kappa_c mu s_y); the net gives the forces. Memoryless.
//  - coulomb:    the kinematic law with |F_t| <= mu F_n per element: elements over the
//                cap slide with mu F_n along the wheel's slip direction.
//  - stick_slip: brush-type. An element entering contact sticks to its ground point;
//                its displacement is the distance from its rim point to the stick point,
//                limited by the Coulomb cone |F_t| <= mu F_n (2D), beyond which the stick
//                point is dragged. Combined slip, saturation and standstill come out of
//                the model; history is committed per element.
//  - none:       frictionless (no law is installed).
#pragma once

#include <memory>
#include <string>

#include "beamtire/beam_params.h"
#include "beamtire/tangential_law.h"

namespace bt::beamtire {

enum class FrictionLawKind { none, kinematic, coulomb, stick_slip };
// Radius r of the slip definition s = 1 - r omega / v (eqs 3.20-3.21).
//  loaded: the hub's height above the contact points along the ground normal, weighted
//          by normal force (follows the load; on level ground the static loaded radius);
//  fixed:  a given value (the thesis uses r = 0.295 m).
enum class RollingRadius { loaded, fixed };

struct FrictionParams {
  FrictionLawKind law = FrictionLawKind::kinematic;
  double mu = 0.4;        // (-) kinematic (sliding) friction coefficient
  double kappa_c = 0.25;  // (-) correction factor of eq. (3.22); kinematic and coulomb
  RollingRadius radius = RollingRadius::loaded;
  double rolling_radius_m = 0.295;  // (m) used when radius == fixed
  // (m/s) smallest reference speed in the slip definitions: the slip is
  // -V_sx / max(|V_x|, |r omega|, |V_s|, v_reg), so it is 0 at exact standstill and goes
  // continuously (linearly in the slip speed) to the +-1 limits below v_reg.
  double slip_reg_speed_mps = 0.01;
  bool lateral = true;  // apply the lateral (z) analogue; false: laterally frictionless
  // (-) stick_slip: the stick limit |F_t| <= mu_static F_n of an element that sticks;
  // a sliding element carries mu F_n and sticks again below it. <= 0: equal to mu.
  double mu_static = 0.0;
  // Relative tolerance of the Coulomb check: an element slides when
  // |F_t| > (1 + cap_rel_tol) mu F_n.
  double cap_rel_tol = 1e-9;

  double stick_limit() const { return mu_static > 0.0 ? mu_static : mu; }
};

const char* law_name(FrictionLawKind k);

// Throws std::invalid_argument naming the offending field.
void validate(const FrictionParams& p);

// Builds the law (null for FrictionLawKind::none). `tyre` gives the net's size and
// stiffnesses (per-element history arrays, Jacobian estimates). Validates both.
std::unique_ptr<TangentialLaw> make_friction_law(const FrictionParams& p,
                                                 const BeamTyreParams& tyre);

}  // namespace bt::beamtire

// Per-element CSV rows of the beam tyre (engine's OUT/elements.csv). Formatting is done
// with integer arithmetic into one growing buffer (no streams), so that writing every
// step of a large net is limited by the disk. Numbers are fixed point with 9 decimals
// (1 nm for lengths, 1 nN for forces), trailing zeros dropped; t_s is written exactly
// (shortest round-trip).
#pragma once

#include <string>

#include "beamtire/beam_tyre.h"

namespace bt::beamtire {

// Column names with units, comma-separated, no newline:
//   step, t_s, i (around), j (across),
//   x_m, y_m, z_m                       deformed tip, world
//   u_theta_m, u_z_m, u_r_m             displacements along the element's e_theta, e_z, e_r
//   F_theta_N, F_z_N, F_r_N             ground force on the element along e_theta, e_z, e_r
//   Fx_world_N, Fy_world_N, Fz_world_N  the same force vector in world axes
//   px_world_m, py_world_m, pz_world_m  where it acts (ray point, BeamTyre::ElementOut::p_W)
//   pressure_Pa                         normal reaction over the footprint h_circ * h_lat
//   in_contact                          0 / 1
// The rows of one step sum to the hub wrench: sum F_W = hub.csv Fx_world_N..Fz_world_N and
// sum (p_W - hub) x F_W = Mx_world_Nm..Mz_world_Nm.
const char* element_csv_header();
// Appended to the header (and each row) when the tyre runs on deformable soil.
const char* element_csv_soil_columns();

// One line per element (or per contact element when contact_only) for the state of the
// tyre's last evaluation: world tip position, displacements, ground forces, contact.
void append_element_rows(const BeamTyre& tyre, std::string& buf, long step, double t_s,
                         bool contact_only);

}  // namespace bt::beamtire

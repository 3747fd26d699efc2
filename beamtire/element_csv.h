// Per-element CSV rows of the beam tyre (engine's OUT/elements.csv). Formatting is done
// with integer arithmetic into one growing buffer (no streams), so that writing every
// step of a large net is limited by the disk. Numbers are fixed point with 9 decimals
// (1 nm for lengths, 1 nN for forces), trailing zeros dropped; t_s is written exactly
// (shortest round-trip).
#pragma once

#include <string>

#include "beamtire/beam_tyre.h"

namespace bt::beamtire {

// Column names with units, comma-separated, no newline.
const char* element_csv_header();
// Appended to the header (and each row) when the tyre runs on deformable soil.
const char* element_csv_soil_columns();

// One line per element (or per contact element when contact_only) for the state of the
// tyre's last evaluation: world tip position, displacements, ground forces, contact.
void append_element_rows(const BeamTyre& tyre, std::string& buf, long step, double t_s,
                         bool contact_only);

}  // namespace bt::beamtire

// How much memory a beam tyre of N_c x N_l elements will hold, from the sizes of the
// state it allocates (beam_tyre_state.h, tread_net.h, soil_contact.h, the friction laws'
// scratch), so that an impossible size is refused before anything is allocated
// (terrain/memory_budget.h). Terms per element, per column, per layer and the lateral
// modes' dense N_l x N_l table (docs/scenario-reference.md lists them).
#pragma once

#include <cstdint>

namespace bt::beamtire {

struct BeamMemoryOptions {
  bool friction = false;  // a tangential law (the largest: stick_slip)
  bool soil = false;      // deformable soil contact
};

struct BeamMemoryEstimate {
  double per_element_B = 0.0;  // arrays sized with the net (N_c N_l)
  double per_column_B = 0.0;   // arrays sized with N_c
  double per_layer_B = 0.0;    // arrays sized with N_l
  double per_mode_B = 0.0;  // per entry of the N_l x N_l mode table (dense lateral transforms only:
                            // LateralModes::automatic)
  double fixed_B = 0.0;     // the ray batch
  // Bytes for N_c x N_l elements (64-bit inputs: no overflow for any user value).
  double total_B(std::int64_t n_circ, std::int64_t n_lat) const;
};

BeamMemoryEstimate beam_tyre_memory(const BeamMemoryOptions& opt);

}  // namespace bt::beamtire

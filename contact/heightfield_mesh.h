// The closed triangle mesh of a heightfield solid, for the FCL back-end: the surface
// (the same two triangles per cell as terrain::HeightGrid), four vertical side walls
// down to z_base = lowest node - base_depth_m, and a base fanned from its centre.
// Outward, counter-clockwise triangles; no FCL here.
#pragma once

#include "contact/mesh_io.h"
#include "terrain/height_grid.h"

namespace bt::contact {

TriangleMesh heightfield_mesh(const terrain::HeightGrid& grid, double base_depth_m);

// Heap bytes the FCL back-end holds for a heightfield of nx x ny nodes once built
// (mesh_object_bytes of its mesh: two triangles per cell plus walls and base); see
// docs/contact.md. The grid back-end holds 8 bytes per node.
double fcl_heightfield_bytes(int nx, int ny);

}  // namespace bt::contact

// Building blocks of Ground::display_mesh (OUT/vtk/ground.vtp): tessellated shapes in
// world coordinates, appended to a DisplayMesh with their object index.
#pragma once

#include <Eigen/Geometry>

#include "contact/ground.h"
#include "contact/mesh_io.h"
#include "terrain/height_grid.h"

namespace bt::contact {

// The plane {x : n . x = offset_m} (n unit) as a square patch centred under the middle
// of region_W, reaching past its corners.
void append_plane_patch(const Eigen::Vector3d& n, double offset_m, const Aabb& region_W, int object,
                        DisplayMesh& out);
// A triangle mesh in shape coordinates, placed by X_WS.
void append_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WS, int object,
                 DisplayMesh& out);
// A sphere (24 x 12 quads) and a cylinder along the shape's z (48 sides, capped).
void append_sphere(double radius_m, const Eigen::Isometry3d& X_WS, int object, DisplayMesh& out);
void append_cylinder(double radius_m, double length_m, const Eigen::Isometry3d& X_WS, int object,
                     DisplayMesh& out);
// The grid's surface triangles (terrain::HeightGrid's split of each cell) of the cells
// under region_W's x-y extent.
void append_grid_surface(const terrain::HeightGrid& grid, const Aabb& region_W, int object,
                         DisplayMesh& out);

}  // namespace bt::contact

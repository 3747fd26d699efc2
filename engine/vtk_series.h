// [output] vtk = true: the run as a ParaView time series (vtk_writer.h formats).
//   OUT/vtk/tyre_NNNNNN.vtp  the tread net at step NNNNNN (models with elements): a quad
//                            surface over the element tips (a closed line for n_lat = 1)
//                            with point data displacement_world_m, force_world_N (ground force,
//                            world), pressure_Pa, in_contact and any ElementFields::extra
//   OUT/vtk/hub_NNNNNN.vtp   the hub centre as one vertex with force_world_N and moment_world_Nm
//                            (the tyre's wrench on the rim, world, about the hub),
//                            velocity_world_mps and omega_radps
//   OUT/vtk/ground.vtp       the rigid ground (Ground::display_mesh) over the region the
//                            run covered, written at the end; cell data object
//   OUT/vtk/soil_NNNNNN.vtp  instead of ground.vtp for a ground whose surface changes
//                            (Ground::display_changes()): its display mesh at step
//                            NNNNNN with its point fields (e.g. sinkage_m)
//   OUT/run.pvd              the collection: every written step lists its files with
//                            the step's time (parts 0 tyre, 1 hub, 2 ground, 3 soil)
// Steps written: 0, every vtk_every_n_steps, and the last.
#pragma once

#include "terrain/soil_grid.h"

#include <cstddef>
#include <memory>
#include <string>

#include "contact/ground.h"
#include "engine/simulation.h"
#include "engine/vtk_writer.h"

namespace bt::engine {

inline constexpr const char* kRunPvd = "run.pvd";
inline constexpr const char* kVtkDir = "vtk";

// A DisplayMesh as triangles with cell data "object" and its point_fields as point
// data (ground.vtp, soil_NNNNNN.vtp); returns the bytes written.
std::size_t write_display_mesh(const std::string& path, const contact::DisplayMesh& m);
// The deformable soil's current surface over region_W's x-y extent (column centres, two
// triangles per cell) with point data sinkage_m (plastic) and max_pressure_Pa.
void soil_display_mesh(const terrain::SoilGrid& soil, const contact::Aabb& region_W,
                       contact::DisplayMesh& out);

// Removes the VTK files of an earlier run in out_dir (run.pvd, vtk/*.vtp, .partial).
void remove_stale_vtk(const std::string& out_dir);

class VtkSeriesWriter {
 public:
  // Creates OUT/vtk and opens OUT/run.pvd.partial. Throws std::runtime_error.
  VtkSeriesWriter(const std::string& out_dir, const Simulation& sim);
  // Every step: widens the region ground.vtp will cover.
  void track(const Simulation& sim);
  // Writes the files of the current step and lists them in the collection.
  void write_step(const Simulation& sim);
  // ground.vtp (rigid grounds), then closes and renames run.pvd.
  void commit(const Simulation& sim);

  long steps_written() const { return steps_; }
  long files_in_vtk_dir() const { return files_; }
  std::size_t vtk_dir_bytes() const { return bytes_; }    // the files in OUT/vtk/
  std::size_t tyre_bytes() const { return tyre_bytes_; }  // tyre_*.vtp only

 private:
  std::string dir_;
  vtk::PvdWriter pvd_;
  ElementFields fields_;
  std::vector<std::int32_t> conn_, offs_;  // the net's cells, built once
  bool quads_ = false;
  contact::Aabb padded_region() const;
  contact::Aabb region_;
  double pad_m_ = 0.5;
  long steps_ = 0, files_ = 0;
  std::size_t bytes_ = 0, tyre_bytes_ = 0;
};

}  // namespace bt::engine

#include "engine/ground_factory.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "contact/heightfield_ground.h"
#include "contact/heightfield_mesh.h"
#include "contact/mesh_io.h"
#include "contact/scene_ground.h"
#include "engine/raster_keys.h"
#include "engine/soil_factory.h"
#include "terrain/grid_io.h"

namespace bt::engine {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string resolve(const std::string& scenario_dir, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || scenario_dir.empty()) return p.string();
  return (std::filesystem::path(scenario_dir) / p).string();
}

// Runs a loader; its error (which names the data file and line) is reported under
// the scenario key that named the file.
template <class F>
auto load(SectionReader& r, const std::string& key, F&& f) {
  try {
    return f();
  } catch (const contact::MeshFormatError& e) {
    r.fail(key, e.what());
  } catch (const terrain::GridFormatError& e) {
    r.fail(key, e.what());
  } catch (const std::invalid_argument& e) {
    r.fail(key, e.what());
  } catch (const terrain::MemoryBudgetError& e) {
    r.fail(key, e.what());
  }
}

// A mesh's FCL object (vertices, triangles and the BVH, mesh_object_bytes) against the
// budget, before the scene builds it.
void check_mesh_size(SectionReader& r, const contact::TriangleMesh& m,
                     const terrain::MemoryBudget& budget) {
  terrain::SizeRequest q;
  q.context = r.file();
  q.count = m.triangles.size();
  q.count_text = r.key_label("file") + ": " + std::to_string(m.vertices_m.size()) +
                 " vertices and " + std::to_string(m.triangles.size()) + " triangles";
  q.unit = "triangles";
  q.unit_one = "triangle";
  q.total_bytes = contact::mesh_object_bytes(m.vertices_m.size(), m.triangles.size());
  try {
    terrain::check_size(budget, q);
  } catch (const terrain::MemoryBudgetError& e) {
    throw ScenarioError(e.what());
  }
}

// position_m = [x, y, z], rpy_deg = [roll, pitch, yaw]: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d read_pose(SectionReader& r) {
  const std::vector<double> p = r.numbers("position_m", {0.0, 0.0, 0.0}, 3);
  const std::vector<double> a = r.numbers("rpy_deg", {0.0, 0.0, 0.0}, 3);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(a[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(a[1] * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(a[0] * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

std::shared_ptr<const contact::TriangleMesh> read_mesh_file(SectionReader& r,
                                                            const std::string& dir,
                                                            const terrain::MemoryBudget& budget) {
  const std::string file = r.optional_string("file").value_or("");
  if (file.empty()) r.fail("file", "is required (an .obj or .stl file)");
  const double scale = r.number("scale", 1.0, Range::positive());
  const std::string path = resolve(dir, file);
  auto mesh = std::make_shared<contact::TriangleMesh>(
      load(r, "file", [&] { return contact::scaled(contact::load_mesh(path), scale); }));
  check_mesh_size(r, *mesh, budget);
  if (mesh->degenerate_dropped + mesh->duplicate_dropped > 0) {
    std::cerr << "beamtire: note: " << path << ": dropped " << mesh->degenerate_dropped
              << " degenerate and " << mesh->duplicate_dropped << " duplicate triangles, "
              << mesh->triangles.size() << " kept\n";
  }
  return mesh;
}

// file, format, origin_m (CSV: first node; GDAL raster: lower-left corner), cell_size_m
// (CSV only), band (GDAL only), offset_m. An ESRI grid is placed by its own header.
std::shared_ptr<const terrain::HeightGrid> read_grid(SectionReader& r, const std::string& dir,
                                                     const terrain::MemoryBudget& budget) {
  const std::string file = r.optional_string("file").value_or("");
  if (file.empty()) r.fail("file", "is required (an .asc, .csv or GDAL raster such as .tif)");
  const std::string path = resolve(dir, file);
  const std::string format = r.string("format", grid_format_of(file), {"asc", "csv", "gdal"});
  const std::vector<double> off = r.numbers("offset_m", {0.0, 0.0, 0.0}, 3);
  terrain::HeightGrid g = [&] {
    if (format == "gdal") {
      for (const char* k : {"cell_size_m", "cell_size_y_m"}) {
        if (r.has(k)) r.fail(k, "a raster read through GDAL takes its cell size from its file");
      }
      return load_raster(r, "file", path).grid;
    }
    refuse_band(r, format);
    if (format == "csv") {
      if (!r.has("origin_m")) r.fail("origin_m", "is required for a CSV grid: [x0, y0] in m");
      if (!r.has("cell_size_m")) r.fail("cell_size_m", "is required for a CSV grid (m)");
      const std::vector<double> o = r.numbers("origin_m", {0.0, 0.0}, 2);
      const double dx = r.required_number("cell_size_m", Range::positive());
      const double dy = r.number("cell_size_y_m", dx, Range::positive());
      return load(r, "file",
                  [&] { return terrain::load_csv_grid(path, o[0], o[1], dx, dy, budget); });
    }
    for (const char* k : {"origin_m", "cell_size_m", "cell_size_y_m"}) {
      if (r.has(k)) {
        r.fail(k,
               "an ESRI .asc grid takes its position and cell size from its header (xllcorner "
               "or xllcenter are world coordinates); offset_m shifts it");
      }
    }
    return load(r, "file", [&] { return terrain::load_esri_ascii(path, budget); });
  }();
  if (off[0] == 0.0 && off[1] == 0.0 && off[2] == 0.0) {
    return std::make_shared<terrain::HeightGrid>(std::move(g));
  }
  std::vector<double> h = g.heights_m();
  for (double& z : h) z += off[2];
  return std::make_shared<terrain::HeightGrid>(g.nx(), g.ny(), g.x0_m() + off[0], g.y0_m() + off[1],
                                               g.dx_m(), g.dy_m(), std::move(h));
}

// The FCL back-end holds ~1.1 kB per heightfield cell (docs/contact.md), the grid
// back-end 8 bytes per node for the same gaps and normals: past the memory budget an
// error (the one rule of size_checks.h), past 256 MB a warning, both with the numbers.
void check_fcl_heightfield_size(SectionReader& r, const terrain::HeightGrid& g,
                                const terrain::MemoryBudget& budget) {
  constexpr double kWarnBytes = 256e6;
  const double bytes = contact::fcl_heightfield_bytes(g.nx(), g.ny());
  const double cells = static_cast<double>(g.nx() - 1) * static_cast<double>(g.ny() - 1);
  terrain::SizeRequest q;
  q.context = r.file();
  q.count_text = r.key_label("contact_backend") + " = \"fcl\" on the " + std::to_string(g.nx()) +
                 " x " + std::to_string(g.ny()) + "-node grid of " + r.key_label("file") +
                 ": (nx - 1) × (ny - 1)";
  q.count = static_cast<std::uint64_t>(cells);
  q.unit = "cells";
  q.unit_one = "cell";
  q.total_bytes = bytes;
  try {
    terrain::check_size(budget, q);
  } catch (const terrain::MemoryBudgetError& e) {
    throw ScenarioError(std::string(e.what()) +
                        "; contact_backend = \"grid\" (the default) needs 8 B per node");
  }
  if (bytes <= kWarnBytes) return;
  std::ostringstream what;
  what << std::setprecision(3) << "the FCL back-end needs about " << bytes / 1e6 << " MB for this "
       << g.nx() << " x " << g.ny() << "-node grid (" << std::lround(bytes / cells)
       << " bytes per cell); contact_backend = \"grid\" (the default) answers the same rays "
          "with "
       << 8.0 * g.nx() * g.ny() / 1e6 << " MB";
  std::cerr << "beamtire: warning: [" << r.path() << "] contact_backend = \"fcl\": " << what.str()
            << "\n";
}

contact::SceneShape read_shape(SectionReader& s, const std::string& dir,
                               const terrain::MemoryBudget& budget) {
  using T = contact::SceneShape::Type;
  contact::SceneShape shape;
  const std::string type = s.string(
      "type", "", {"box", "cylinder", "sphere", "convex", "mesh", "halfspace", "heightfield"});
  const std::string name = s.string("name", "");
  shape.label = name.empty() ? s.path() : name + " (" + s.path() + ")";
  if (type == "heightfield") {
    const auto grid = read_grid(s, dir, budget);
    const double depth = s.number("base_depth_m", 1.0, Range::positive());
    check_fcl_heightfield_size(s, *grid, budget);
    shape.type = T::mesh;
    shape.mesh = std::make_shared<contact::TriangleMesh>(contact::heightfield_mesh(*grid, depth));
    s.finish();
    return shape;
  }
  shape.X_WS = read_pose(s);
  if (type == "box") {
    shape.type = T::box;
    const std::vector<double> v = s.numbers("size_m", {0.0, 0.0, 0.0}, 3);
    if (!s.has("size_m")) s.fail("size_m", "is required: [x, y, z] full side lengths in m");
    for (double x : v) {
      if (!(x > 0.0)) s.fail("size_m", "side lengths must be > 0");
    }
    shape.size_m = Eigen::Vector3d(v[0], v[1], v[2]);
  } else if (type == "cylinder") {
    shape.type = T::cylinder;
    shape.radius_m = s.required_number("radius_m", Range::positive());
    shape.length_m = s.required_number("length_m", Range::positive());
  } else if (type == "sphere") {
    shape.type = T::sphere;
    shape.radius_m = s.required_number("radius_m", Range::positive());
  } else if (type == "convex" || type == "mesh") {
    shape.type = type == "convex" ? T::convex : T::mesh;
    shape.mesh = read_mesh_file(s, dir, budget);
  } else {  // halfspace through (0, 0, height_m) of its frame, solid below
    shape.type = T::halfspace;
    const std::vector<double> n = s.numbers("normal", {0.0, 0.0, 1.0}, 3);
    const Eigen::Vector3d nv(n[0], n[1], n[2]);
    if (!(nv.norm() > 0.0)) s.fail("normal", "must be a non-zero vector");
    shape.normal = nv.normalized();
    shape.offset_m = shape.normal.z() * s.number("height_m", 0.0);
  }
  s.finish();
  return shape;
}

std::unique_ptr<contact::Ground> make_scene(SectionReader& ground,
                                            const std::vector<contact::SceneShape>& shapes) {
  try {
    return std::make_unique<contact::SceneGround>(shapes);
  } catch (const std::invalid_argument& e) {
    ground.fail_section(e.what());
  }
}

}  // namespace

std::unique_ptr<contact::Ground> make_ground(SectionReader& ground, const std::string& scenario_dir,
                                             ScenarioDocument* doc,
                                             std::unique_ptr<terrain::SoilGrid>* soil,
                                             std::string* soil_description,
                                             const terrain::MemoryBudget& budget) {
  const std::string type =
      ground.string("type", "plane", {"plane", "heightfield", "mesh", "scene", "soil"});
  std::unique_ptr<contact::Ground> g;
  if (type == "soil") {
    if (!doc || !soil) ground.fail("type", "deformable soil is not available here");
    SectionReader s = doc->section("soil");
    SoilSetup setup = make_soil(s, scenario_dir, budget);
    s.finish();
    *soil = std::move(setup.grid);
    if (soil_description) *soil_description = setup.description;
    g = std::move(setup.surface);
  } else if (type == "plane") {
    // A level or inclined rigid plane through the point (0, 0, height_m).
    const std::string backend = ground.string("contact_backend", "analytic", {"analytic", "fcl"});
    const double height_m = ground.number("height_m", 0.0);
    const std::vector<double> n = ground.numbers("normal", {0.0, 0.0, 1.0}, 3);
    const Eigen::Vector3d normal(n[0], n[1], n[2]);
    if (!(normal.norm() > 0.0)) ground.fail("normal", "must be a non-zero vector");
    const Eigen::Vector3d unit = normal.normalized();
    if (backend == "analytic") {
      g = std::make_unique<contact::PlaneGround>(unit, unit.z() * height_m);
    } else {
      contact::SceneShape hs;
      hs.type = contact::SceneShape::Type::halfspace;
      hs.label = "plane";
      hs.normal = unit;
      hs.offset_m = unit.z() * height_m;
      g = make_scene(ground, {hs});
    }
  } else if (type == "heightfield") {
    const std::string backend = ground.string("contact_backend", "grid", {"grid", "fcl"});
    const auto grid = read_grid(ground, scenario_dir, budget);
    const double depth = ground.number("base_depth_m", 1.0, Range::positive());
    if (backend == "grid") {
      g = std::make_unique<contact::HeightfieldGround>(grid, depth);
    } else {
      check_fcl_heightfield_size(ground, *grid, budget);
      contact::SceneShape m;
      m.type = contact::SceneShape::Type::mesh;
      m.label = "heightfield";
      m.mesh = std::make_shared<contact::TriangleMesh>(contact::heightfield_mesh(*grid, depth));
      g = make_scene(ground, {m});
    }
  } else if (type == "mesh") {
    ground.string("contact_backend", "fcl", {"fcl"});
    contact::SceneShape m;
    m.type = contact::SceneShape::Type::mesh;
    m.label = "mesh";
    m.X_WS = read_pose(ground);
    m.mesh = read_mesh_file(ground, scenario_dir, budget);
    g = make_scene(ground, {m});
  } else {  // scene
    ground.string("contact_backend", "fcl", {"fcl"});
    std::vector<contact::SceneShape> shapes;
    for (SectionReader& s : ground.table_array("shape"))
      shapes.push_back(read_shape(s, scenario_dir, budget));
    if (shapes.empty()) ground.fail("shape", "a scene needs at least one [[ground.shape]]");
    g = make_scene(ground, shapes);
  }
  // The run sets OpenMP's thread count before building the ground.
  g->set_threads(omp_get_max_threads());
  return g;
}

}  // namespace bt::engine

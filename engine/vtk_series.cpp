#include "engine/vtk_series.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "terrain/soil_grid.h"

namespace bt::engine {

namespace fs = std::filesystem;

void remove_stale_vtk(const std::string& out_dir) {
  std::error_code ec;
  const fs::path d(out_dir);
  fs::remove(d / kRunPvd, ec);
  fs::remove(d / (std::string(kRunPvd) + ".partial"), ec);
  const fs::path v = d / kVtkDir;
  if (!fs::is_directory(v, ec)) return;
  for (const auto& entry : fs::directory_iterator(v, ec)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.starts_with("tyre_") || name.starts_with("hub_") ||
                      name.starts_with("soil_") || name.starts_with("ground.");
    if (ours && (name.ends_with(".vtp") || name.ends_with(".vts") || name.ends_with(".partial")))
      fs::remove(entry.path(), ec);
  }
}

VtkSeriesWriter::VtkSeriesWriter(const std::string& out_dir, const Simulation& sim)
    : dir_(out_dir), pvd_((fs::path(out_dir) / kRunPvd).string()) {
  fs::create_directories(fs::path(out_dir) / kVtkDir);
  region_.lo_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  region_.hi_W = -region_.lo_W;
  if (const ElementRows* rows = sim.tyre().element_rows()) {
    rows->fill_fields(fields_);
    const int nc = fields_.n_circ, nl = fields_.n_lat;
    // Quads (i, j), (i+1, j), (i+1, j+1), (i, j+1): e_theta x y_C = e_r, so they face
    // outward. One layer: a closed line around the tyre.
    quads_ = nl >= 2;
    const int per = quads_ ? 4 : 2;
    const long cells = quads_ ? static_cast<long>(nc) * (nl - 1) : nc;
    conn_.reserve(static_cast<std::size_t>(per * cells));
    offs_.reserve(static_cast<std::size_t>(cells));
    for (int i = 0; i < nc; ++i) {
      const int ip = (i + 1) % nc;
      if (!quads_) {
        conn_.insert(conn_.end(), {i, ip});
      } else {
        for (int j = 0; j + 1 < nl; ++j)
          conn_.insert(conn_.end(), {i * nl + j, ip * nl + j, ip * nl + j + 1, i * nl + j + 1});
      }
    }
    for (long c = 1; c <= cells; ++c) offs_.push_back(static_cast<std::int32_t>(per * c));
  }
  track(sim);
}

void VtkSeriesWriter::track(const Simulation& sim) {
  const TyreOutput& o = sim.tyre_output();
  for (const Eigen::Vector3d& p : {sim.rim().p_W, o.p_contact_W}) {
    region_.lo_W = region_.lo_W.cwiseMin(p);
    region_.hi_W = region_.hi_W.cwiseMax(p);
  }
  pad_m_ = std::max(pad_m_, 0.5 + o.loaded_radius_m);
}

void VtkSeriesWriter::write_step(const Simulation& sim) {
  const long n = sim.step_index();
  const double t = sim.t();
  char num[32];
  std::snprintf(num, sizeof num, "%06ld", n);
  const fs::path vdir = fs::path(dir_) / kVtkDir;

  if (const ElementRows* rows = sim.tyre().element_rows()) {
    rows->fill_fields(fields_);
    const std::size_t ne = fields_.pressure_Pa.size();
    vtk::PolyData pd;
    pd.points = {"", vtk::ScalarType::float32, 3, fields_.tip_W.data(), ne};
    vtk::Cells& c = quads_ ? pd.polys : pd.lines;
    c = {conn_.data(), offs_.data(), offs_.size()};
    pd.point_data = {{"displacement_world_m", vtk::ScalarType::float32, 3, fields_.u_W.data(), ne},
                     {"force_world_N", vtk::ScalarType::float32, 3, fields_.F_W.data(), ne},
                     {"pressure_Pa", vtk::ScalarType::float32, 1, fields_.pressure_Pa.data(), ne},
                     {"in_contact", vtk::ScalarType::uint8, 1, fields_.in_contact.data(), ne}};
    for (const auto& [name, v] : fields_.extra)
      pd.point_data.push_back({name, vtk::ScalarType::float32, 1, v.data(), v.size()});
    const std::string file = std::string("tyre_") + num + ".vtp";
    const std::size_t b = vtk::write_polydata((vdir / file).string(), pd);
    bytes_ += b;
    tyre_bytes_ += b;
    ++files_;
    pvd_.add(t, 0, std::string(kVtkDir) + "/" + file);
  }

  {
    const RimState& r = sim.rim();
    const TyreOutput& o = sim.tyre_output();
    const double p[3] = {r.p_W.x(), r.p_W.y(), r.p_W.z()};
    const double F[3] = {o.F_W.x(), o.F_W.y(), o.F_W.z()};
    const double M[3] = {o.M_W.x(), o.M_W.y(), o.M_W.z()};
    const double v[3] = {r.v_W.x(), r.v_W.y(), r.v_W.z()};
    const double w = r.omega_radps;
    const std::int32_t conn[1] = {0}, offs[1] = {1};
    vtk::PolyData pd;
    pd.points = {"", vtk::ScalarType::float64, 3, p, 1};
    pd.verts = {conn, offs, 1};
    pd.point_data = {{"force_world_N", vtk::ScalarType::float64, 3, F, 1},
                     {"moment_world_Nm", vtk::ScalarType::float64, 3, M, 1},
                     {"velocity_world_mps", vtk::ScalarType::float64, 3, v, 1},
                     {"omega_radps", vtk::ScalarType::float64, 1, &w, 1}};
    const std::string file = std::string("hub_") + num + ".vtp";
    bytes_ += vtk::write_polydata((vdir / file).string(), pd);
    ++files_;
    pvd_.add(t, 1, std::string(kVtkDir) + "/" + file);
  }
  if (sim.soil() || sim.ground().display_changes()) {
    // A deformable ground: its surface at this step, over the region covered so far.
    contact::DisplayMesh m;
    if (sim.soil()) {
      soil_display_mesh(*sim.soil(), padded_region(), m);
    } else {
      sim.ground().display_mesh(padded_region(), m);
    }
    const std::string file = std::string("soil_") + num + ".vtp";
    bytes_ += write_display_mesh((vdir / file).string(), m);
    ++files_;
    pvd_.add(t, 3, std::string(kVtkDir) + "/" + file);
  } else {
    pvd_.add(t, 2, std::string(kVtkDir) + "/ground.vtp");
  }
  ++steps_;
}

void soil_display_mesh(const terrain::SoilGrid& soil, const contact::Aabb& region_W,
                       contact::DisplayMesh& out) {
  // Column centres of the region (at most 2048 per side: coarser strides beyond), two
  // triangles per cell, the current surface z0 - s_p with the plastic sinkage and the
  // largest pressure as point data.
  long ix0 = soil.cell_x(region_W.lo_W.x()), ix1 = soil.cell_x(region_W.hi_W.x());
  long iy0 = soil.cell_y(region_W.lo_W.y()), iy1 = soil.cell_y(region_W.hi_W.y());
  const long sx = std::max(1L, (ix1 - ix0) / 2048 + 1), sy = std::max(1L, (iy1 - iy0) / 2048 + 1);
  const long nx = (ix1 - ix0) / sx + 1, ny = (iy1 - iy0) / sy + 1;
  if (nx < 2 || ny < 2) return;
  std::vector<float> sink, pmax;
  sink.reserve(static_cast<std::size_t>(nx * ny));
  pmax.reserve(static_cast<std::size_t>(nx * ny));
  const int base = static_cast<int>(out.vertices_m.size());
  for (long b = 0; b < ny; ++b) {
    for (long a = 0; a < nx; ++a) {
      const long ix = ix0 + a * sx, iy = iy0 + b * sy;
      const double x = soil.cell_center_x(ix), y = soil.cell_center_y(iy);
      const terrain::SoilCell* cell = soil.find(ix, iy);
      const double sp = cell ? static_cast<double>(cell->plastic_sinkage_m) : 0.0;
      out.vertices_m.emplace_back(x, y, soil.surface0_m(x, y) - sp);
      sink.push_back(static_cast<float>(sp));
      pmax.push_back(cell ? cell->max_pressure_Pa : 0.0f);
    }
  }
  for (long b = 0; b + 1 < ny; ++b) {
    for (long a = 0; a + 1 < nx; ++a) {
      const int v00 = base + static_cast<int>(b * nx + a), v10 = v00 + 1;
      const int v01 = v00 + static_cast<int>(nx), v11 = v01 + 1;
      out.triangles.push_back({v00, v10, v11});
      out.triangles.push_back({v00, v11, v01});
      out.object.push_back(0);
      out.object.push_back(0);
    }
  }
  out.point_fields.emplace_back("sinkage_m", std::move(sink));
  out.point_fields.emplace_back("max_pressure_Pa", std::move(pmax));
}

std::size_t write_display_mesh(const std::string& path, const contact::DisplayMesh& m) {
  std::vector<std::int32_t> conn, offs;
  conn.reserve(3 * m.triangles.size());
  offs.reserve(m.triangles.size());
  for (const auto& t : m.triangles) {
    conn.insert(conn.end(), {t[0], t[1], t[2]});
    offs.push_back(static_cast<std::int32_t>(conn.size()));
  }
  std::vector<std::int32_t> object(m.object.begin(), m.object.end());
  object.resize(m.triangles.size(), 0);
  vtk::PolyData pd;
  pd.points = {"", vtk::ScalarType::float64, 3, m.vertices_m.data(), m.vertices_m.size()};
  pd.polys = {conn.data(), offs.data(), offs.size()};
  pd.cell_data = {{"object", vtk::ScalarType::int32, 1, object.data(), object.size()}};
  for (const auto& [name, v] : m.point_fields)
    pd.point_data.push_back({name, vtk::ScalarType::float32, 1, v.data(), v.size()});
  return vtk::write_polydata(path, pd);
}

contact::Aabb VtkSeriesWriter::padded_region() const {
  contact::Aabb region = region_;
  region.lo_W.array() -= pad_m_;
  region.hi_W.array() += pad_m_;
  return region;
}

void VtkSeriesWriter::commit(const Simulation& sim) {
  if (!sim.soil() && !sim.ground().display_changes()) {
    contact::DisplayMesh m;
    sim.ground().display_mesh(padded_region(), m);
    bytes_ += write_display_mesh((fs::path(dir_) / kVtkDir / "ground.vtp").string(), m);
    ++files_;
  }
  pvd_.commit();
}

}  // namespace bt::engine

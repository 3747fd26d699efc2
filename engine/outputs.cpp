#include "engine/outputs.h"

#include "engine/tree_format.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace bt::engine {

PartialFile::PartialFile(std::string path) : path_(std::move(path)), partial_(path_ + ".partial") {
  f_ = std::fopen(partial_.c_str(), "wb");
  if (f_ == nullptr) {
    throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(errno));
  }
  // A large buffer: rows are short and many.
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

PartialFile::~PartialFile() {
  if (f_ != nullptr) std::fclose(f_);
}

void PartialFile::write(const void* data, std::size_t bytes) {
  if (bytes > 0 && std::fwrite(data, 1, bytes, f_) != bytes) {
    throw std::runtime_error("write error on " + partial_ + ": " + std::strerror(errno));
  }
}

void PartialFile::commit() {
  const bool ok = std::fflush(f_) == 0 && std::ferror(f_) == 0;
  std::fclose(f_);
  f_ = nullptr;
  if (!ok) throw std::runtime_error("write error on " + partial_);
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename " + partial_ + ": " + ec.message());
}

const char* HubCsvWriter::header() {
  return "step,t_s,x_m,y_m,z_m,phi_rad,vx_mps,vy_mps,vz_mps,omega_radps,slip,slip_angle_rad,"
         "Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,Fx_world_N,Fy_world_N,Fz_world_N,Mx_world_Nm,My_world_"
         "Nm,Mz_world_Nm,"
         "loaded_radius_m,contact,newton_iterations,sinkage_m\n";
}

HubCsvWriter::HubCsvWriter(const std::string& path) : file_(path) {
  std::fputs(header(), file_.get());
}

void HubCsvWriter::row(const Simulation& sim) {
  const RimState& r = sim.rim();
  const TyreOutput& o = sim.tyre_output();
  // %.10g keeps ten significant digits: well below any physical resolution.
  std::fprintf(file_.get(),
               "%ld,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
               "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
               "%.10g,%d,%d,%.10g\n",
               sim.step_index(), sim.t(), r.p_W.x(), r.p_W.y(), r.p_W.z(), r.phi_rad, r.v_W.x(),
               r.v_W.y(), r.v_W.z(), r.omega_radps, o.slip, o.slip_angle_rad, o.F_H.x(), o.F_H.y(),
               o.F_H.z(), o.M_H.x(), o.M_H.y(), o.M_H.z(), o.F_W.x(), o.F_W.y(), o.F_W.z(),
               o.M_W.x(), o.M_W.y(), o.M_W.z(), o.loaded_radius_m, o.in_contact ? 1 : 0,
               sim.last_report().iterations, o.sinkage_m);
}

ElementsCsvWriter::ElementsCsvWriter(const std::string& path, const ElementRows& rows,
                                     bool contact_only)
    : file_(path), rows_(rows), contact_only_(contact_only) {
  file_.write(rows_.csv_header() + "\n");
}

void ElementsCsvWriter::rows(long step, double t_s) {
  buf_.clear();
  rows_.append_csv_rows(buf_, step, t_s, contact_only_);
  file_.write(buf_);
}

void write_json_file(const std::string& path, const toml::table& t) {
  PartialFile f(path);
  std::ostringstream s;
  write_json(s, t);
  f.write(s.str());
  f.commit();
}

void write_toml_file(const std::string& path, const toml::table& t) {
  PartialFile f(path);
  std::ostringstream s;
  s << "# Resolved scenario written by beamtire " BT_VERSION
       ": every key with the value the run used.\n"
       "# Re-run with: beamtire run "
    << std::filesystem::path(path).filename().string() << "\n"
    << "\n";
  write_toml(s, t);
  f.write(s.str());
  f.commit();
}

}  // namespace bt::engine

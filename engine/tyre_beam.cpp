#include "engine/tyre_beam.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "beamtire/element_csv.h"
#include "engine/size_checks.h"

namespace bt::engine {

namespace {
beamtire::BeamSection read_section(SectionReader s) {
  beamtire::BeamSection b;
  b.E_Pa = s.required_number("E_Pa", Range::positive());
  b.A_m2 = s.required_number("A_m2", Range::non_negative());
  b.I_m4 = s.required_number("I_m4", Range::non_negative());
  b.L_m = s.required_number("L_m", Range::positive());
  s.finish();
  return b;
}
}  // namespace

beamtire::BeamTyreParams read_beam_tyre(SectionReader& t, const TyreBuildContext* ctx) {
  beamtire::BeamTyreParams p;
  // 64-bit: their product is checked before it is ever formed in int.
  const long long n_circ = t.integer("n_circ", p.n_circ, 3, 100'000'000);
  const long long n_lat = t.integer("n_lat", p.n_lat, 1, 100'000);
  p.r_ref_m = t.number("unloaded_radius_m", p.r_ref_m, Range::positive());
  p.r_rim_m = t.number("rim_radius_m", p.r_rim_m, Range::positive());
  if (!(p.r_rim_m < p.r_ref_m)) t.fail("rim_radius_m", "must be smaller than unloaded_radius_m");
  p.width_m = t.number("width_m", p.width_m, Range::positive());
  if (ctx) check_beam_tyre_size(t, n_circ, n_lat, p.width_m, p.r_ref_m, *ctx);
  p.n_circ = static_cast<int>(n_circ);
  p.n_lat = static_cast<int>(n_lat);
  const std::string mode = t.string("stiffness", "element", {"element", "distributed", "beam"});
  const Range k_range = Range::non_negative();
  if (mode == "element") {
    beamtire::ElementStiffness& k = p.k;
    k.theta_axial_Npm = t.number("k_theta_axial_Npm", k.theta_axial_Npm, k_range);
    k.theta_lateral_Npm = t.number("k_theta_lateral_Npm", k.theta_lateral_Npm, k_range);
    k.z_axial_Npm = t.number("k_z_axial_Npm", k.z_axial_Npm, k_range);
    k.z_lateral_Npm = t.number("k_z_lateral_Npm", k.z_lateral_Npm, k_range);
    k.r_axial_Npm = t.number("k_r_axial_Npm", k.r_axial_Npm, Range::positive());
    k.r_lateral_Npm = t.number("k_r_lateral_Npm", k.r_lateral_Npm, Range::positive());
  } else if (mode == "distributed") {
    // Default: the thesis's per-element values on its 1080-element (360 x 3) net.
    beamtire::BeamTyreParams ref = p;
    ref.n_circ = 360;
    ref.n_lat = 3;
    ref.k = beamtire::ElementStiffness{};
    beamtire::DistributedStiffness d = beamtire::to_distributed(ref.k, ref);
    d.K_r_axial_Npm3 = t.number("K_r_axial_Npm3", d.K_r_axial_Npm3, Range::positive());
    d.K_r_lateral_Npm3 = t.number("K_r_lateral_Npm3", d.K_r_lateral_Npm3, Range::positive());
    d.S_theta_axial_Npm = t.number("S_theta_axial_Npm", d.S_theta_axial_Npm, k_range);
    d.S_theta_lateral_Npm = t.number("S_theta_lateral_Npm", d.S_theta_lateral_Npm, k_range);
    d.S_z_axial_Npm = t.number("S_z_axial_Npm", d.S_z_axial_Npm, k_range);
    d.S_z_lateral_Npm = t.number("S_z_lateral_Npm", d.S_z_lateral_Npm, k_range);
    p.k = beamtire::to_element(d, p);
  } else {
    const beamtire::BeamSection circ = read_section(t.section("beam_circ"));
    const beamtire::BeamSection lat = read_section(t.section("beam_lat"));
    const beamtire::BeamSection radial = read_section(t.section("beam_radial"));
    p.k = beamtire::from_beams(circ, lat, radial);
    if (!(p.k.r_axial_Npm > 0.0)) t.fail("beam_radial", "A_m2 must be > 0 (k_r,axial = EA/L)");
    if (!(p.k.r_lateral_Npm > 0.0)) t.fail("beam_radial", "I_m4 must be > 0 (k_r,lateral)");
  }
  p.damping_r_Nspm = t.number("damping_r_Nspm", p.damping_r_Nspm, Range::non_negative());
  p.green_tol = t.number("green_tol", p.green_tol, Range::open(0.0, 1e-2));
  p.solve_tol_m = t.number("solve_tol_m", p.solve_tol_m, Range::positive());
  try {
    beamtire::validate(p);
  } catch (const std::invalid_argument& e) {
    t.fail_section(e.what());
  }
  return p;
}

BeamTyreModel::BeamTyreModel(const beamtire::BeamTyreParams& p) : tyre_(p) {}

void BeamTyreModel::set_friction(std::unique_ptr<beamtire::TangentialLaw> law) {
  law_ = std::move(law);
  tyre_.set_tangential_law(law_.get());
}

beamtire::RimPose BeamTyreModel::pose(const RimState& rim) {
  beamtire::RimPose p;
  p.p_W = rim.p_W;
  p.R_WC = wheel_frame(rim.yaw_rad, rim.camber_rad);
  p.phi_rad = rim.phi_rad;
  p.v_W = rim.v_W;
  p.omega_radps = rim.omega_radps;
  return p;
}

void BeamTyreModel::evaluate(const RimState& rim, const contact::Ground& ground,
                             const StepContext& ctx, TyreOutput& out, TyreJacobian* jac) {
  const beamtire::RimPose ps = pose(rim);
  beamtire::BeamJacobian bj;
  try {
    tyre_.evaluate(ps, ground, ctx.dt_s, jac ? &bj : nullptr);
  } catch (const std::runtime_error& e) {
    std::ostringstream m;
    m << e.what() << " (step " << ctx.step << ", t = " << ctx.t_s << " s)";
    throw std::runtime_error(m.str());
  }
  const beamtire::BeamResult& r = tyre_.result();
  out = TyreOutput{};
  out.F_W = r.F_W;
  out.M_W = r.M_W;
  out.F_H = r.F_H;
  out.M_H = r.M_H;
  out.p_contact_W = r.patch.p_cop_W;
  out.loaded_radius_m = r.patch.loaded_radius_m;
  out.in_contact = r.patch.n_contact > 0;
  out.sinkage_m = r.sinkage_m;
  // Kinematic slip at the centre of pressure (outputs only; forces come from the net).
  const Eigen::Vector3d x_H = r.R_WH.col(0), y_H = r.R_WH.col(1);
  const double Vx = rim.v_W.dot(x_H), Vy = rim.v_W.dot(y_H);
  const double Vr = rim.omega_radps * out.loaded_radius_m;
  if (std::abs(Vx) > 1e-9 || std::abs(Vr) > 1e-9)
    out.slip = (Vr - Vx) / std::max(std::abs(Vx), 1e-3);
  if (std::abs(Vx) > 1e-9) out.slip_angle_rad = std::atan2(-Vy, std::abs(Vx));
  if (jac) {
    jac->dQ_dq = bj.dQ_dq;
    jac->dQ_dv = bj.dQ_dv;
    jac->valid = true;
  }
}

bool BeamTyreModel::jacobian(TyreJacobian& jac) {
  beamtire::BeamJacobian bj;
  tyre_.jacobian(bj);
  jac.dQ_dq = bj.dQ_dq;
  jac.dQ_dv = bj.dQ_dv;
  jac.valid = true;
  return true;
}

void BeamTyreModel::commit(const RimState& rim, const contact::Ground& ground,
                           const StepContext& ctx) {
  try {
    tyre_.commit(pose(rim), ground, ctx.dt_s);
  } catch (const std::runtime_error& e) {
    std::ostringstream m;
    m << e.what() << " (step " << ctx.step << ", t = " << ctx.t_s << " s)";
    throw std::runtime_error(m.str());
  }
  // Checked on accepted states only: Newton trial states and the rig's settling
  // search may probe deeper.
  const beamtire::BeamResult& r = tyre_.result();
  const double beam_length = tyre_.params().r_ref_m - tyre_.params().r_rim_m;
  if (r.max_deflection_m > beam_length) {
    std::ostringstream m;
    m << "beam tyre: tread compressed through the rim (radial deflection " << r.max_deflection_m
      << " m > beam length r_ref - r_rim = " << beam_length << " m; step " << ctx.step
      << ", t = " << ctx.t_s << " s): the load is beyond the model";
    throw std::runtime_error(m.str());
  }
  if (r.rim_sinkage_m > 0.0) {
    std::ostringstream m;
    m << "beam tyre: the rim sank into the soil (" << r.rim_sinkage_m
      << " m below the undisturbed surface; step " << ctx.step << ", t = " << ctx.t_s
      << " s): only the tread bears on the soil in this model, so deeper sinkage is beyond it";
    throw std::runtime_error(m.str());
  }
}

std::string BeamTyreModel::csv_header() const {
  std::string h = beamtire::element_csv_header();
  if (tyre_.soil()) h += beamtire::element_csv_soil_columns();
  return h;
}

void BeamTyreModel::append_csv_rows(std::string& buf, long step, double t_s,
                                    bool contact_only) const {
  beamtire::append_element_rows(tyre_, buf, step, t_s, contact_only);
}

void BeamTyreModel::fill_fields(ElementFields& f) const {
  const auto n = static_cast<std::size_t>(tyre_.size());
  f.n_circ = tyre_.n_circ();
  f.n_lat = tyre_.n_lat();
  f.tip_W.resize(3 * n);
  f.u_W.resize(3 * n);
  f.F_W.resize(3 * n);
  f.pressure_Pa.resize(n);
  f.in_contact.resize(n);
  beamtire::BeamTyre::ElementOut o;
  for (std::size_t e = 0; e < n; ++e) {
    tyre_.element_out(static_cast<int>(e), o);
    for (int k = 0; k < 3; ++k) {
      f.tip_W[3 * e + k] = static_cast<float>(o.tip_W[k]);
      f.u_W[3 * e + k] = static_cast<float>(o.u_W[k]);
      f.F_W[3 * e + k] = static_cast<float>(o.F_W[k]);
    }
    f.pressure_Pa[e] = static_cast<float>(o.pressure_Pa);
    f.in_contact[e] = o.contact ? 1 : 0;
  }
  if (tyre_.soil()) {
    std::vector<float> sink(n), shear(n);
    for (std::size_t e = 0; e < n; ++e) {
      tyre_.element_out(static_cast<int>(e), o);
      sink[e] = static_cast<float>(o.sinkage_m);
      shear[e] = static_cast<float>(o.shear_disp_m);
    }
    f.extra.clear();
    f.extra.emplace_back("sinkage_m", std::move(sink));
    f.extra.emplace_back("shear_disp_m", std::move(shear));
  }
}

std::vector<std::pair<std::string, double>> BeamTyreModel::stage_seconds() const {
  const beamtire::StageTimes& t = tyre_.stage_times();
  std::vector<std::pair<std::string, double>> v;
  for (int k = 0; k < static_cast<int>(beamtire::Stage::count); ++k)
    v.emplace_back(beamtire::kStageNames[static_cast<std::size_t>(k)],
                   t.seconds[static_cast<std::size_t>(k)]);
  return v;
}

}  // namespace bt::engine

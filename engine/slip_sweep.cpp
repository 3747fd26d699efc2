#include "engine/slip_sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

#include "engine/ground_factory.h"
#include "engine/outputs.h"
#include "engine/size_checks.h"
#include "engine/tyre_factory.h"

namespace bt::engine {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// A slip_sweep.csv row: 9 values of up to 14 characters, twice for the text's growth.
constexpr double kCsvBytesPerPoint = 2.0 * 9.0 * 14.0;

// The [slip_sweep] section (keys and meaning in slip_sweep.h).
struct SweepParams {
  std::vector<std::string> laws;  // friction laws, in the order they are swept
  double load_N = 3000.0;         // vertical load the hub height carries
  double speed_mps = 1.0;         // hub speed along x
  double kappa_min = -0.5;        // longitudinal slip grid ...
  double kappa_max = 0.5;
  int kappa_points = 21;        // ... with this many points (0: no kappa sweep)
  double alpha_max_deg = 10.0;  // slip-angle grid from -max to +max ...
  int alpha_points = 21;        // ... with this many points (0: no alpha sweep)
  double camber_deg = 0.0;      // inclination during both sweeps
  double dt_s = 0.002;          // rolling step between points
  double settle_m = 0.5;        // distance rolled at each point
  double average_m = 0.1;       // its last part, over which forces are averaged
};

SweepParams read_sweep(SectionReader& s) {
  SweepParams p;
  const std::string laws = s.string("laws", "kinematic,coulomb,stick_slip");
  std::stringstream ss(laws);
  for (std::string w; std::getline(ss, w, ',');) {
    while (!w.empty() && w.front() == ' ') w.erase(w.begin());
    while (!w.empty() && w.back() == ' ') w.pop_back();
    if (w != "kinematic" && w != "coulomb" && w != "stick_slip" && w != "none") {
      s.fail("laws", "\"" + w + "\" is not a friction law (none, kinematic, coulomb, stick_slip)");
    }
    p.laws.push_back(w);
  }
  if (p.laws.empty()) s.fail("laws", "names no law");
  p.load_N = s.number("load_N", p.load_N, Range::positive());
  p.speed_mps = s.number("speed_mps", p.speed_mps, Range::positive());
  p.kappa_min = s.number("kappa_min", p.kappa_min, Range::closed(-1.0, 10.0));
  p.kappa_max = s.number("kappa_max", p.kappa_max, Range::closed(-1.0, 10.0));
  if (p.kappa_max < p.kappa_min) s.fail("kappa_max", "is below kappa_min");
  p.kappa_points = static_cast<int>(s.integer("kappa_points", p.kappa_points, 0, 100000));
  p.alpha_max_deg = s.number("alpha_max_deg", p.alpha_max_deg, Range::closed(0.0, 45.0));
  p.alpha_points = static_cast<int>(s.integer("alpha_points", p.alpha_points, 0, 100000));
  p.camber_deg = s.number("camber_deg", p.camber_deg, Range::closed(-45.0, 45.0));
  p.dt_s = s.number("dt_s", p.dt_s, Range::closed(1e-6, 0.1));
  p.settle_m = s.number("settle_m", p.settle_m, Range::positive());
  p.average_m = s.number("average_m", p.average_m, Range::positive());
  if (p.average_m > p.settle_m) s.fail("average_m", "is longer than settle_m");
  s.finish();
  return p;
}

double grid(double lo, double hi, int n, int k) {
  return n <= 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * k / (n - 1);
}

// Hub height where the frictionless, static tyre carries `load` (bisection).
double height_for_load(TyreModel& tyre, const contact::Ground& ground, RimState rim, double load,
                       double r_hint) {
  StepContext ctx;  // dt = 0: static
  TyreOutput out;
  auto Fz = [&](double z) {
    rim.p_W.z() = z;
    tyre.evaluate(rim, ground, ctx, out, nullptr);
    return out.F_W.z();
  };
  double hi = r_hint, lo = r_hint;
  for (int k = 0; Fz(hi) > load; ++k) {
    if (k > 60) throw std::runtime_error("slip sweep: no hub height carries the load");
    hi += 0.01;
  }
  double step = 1e-3;
  for (int k = 0; Fz(lo) < load; ++k, step *= 1.5) {
    if (k > 60) throw std::runtime_error("slip sweep: the tyre cannot carry load_N");
    lo -= step;
  }
  for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
    const double mid = 0.5 * (lo + hi);
    (Fz(mid) > load ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The averaged TYDEX-W loads at one sweep point.
struct PointLoads {
  Eigen::Vector3d F_N = Eigen::Vector3d::Zero();
  double Mz_Nm = 0.0;
  double sinkage_m = 0.0;
};

// One law's tyre rolled from point to point at the hub height that carries the load;
// its state (stick, soil) carries over from one point to the next.
class PointRoller {
 public:
  PointRoller(TyreModel& tyre, const contact::Ground& ground, bool on_soil, const SweepParams& P,
              std::string law)
      : tyre_(tyre), ground_(ground), on_soil_(on_soil), P_(P), law_(std::move(law)) {
    rim_.camber_rad = P.camber_deg * kDeg;
    h_ = height_for_load(tyre, ground, rim_, P.load_N, 0.3);
    rim_.p_W = Eigen::Vector3d(0.0, 0.0, h_);
    const double V = P.speed_mps;
    settle_steps_ = std::max(1L, std::lround(P.settle_m / (V * P.dt_s)));
    avg_steps_ = std::max(1L, std::min(settle_steps_, std::lround(P.average_m / (V * P.dt_s))));
  }

  // Rolls settle_m at (kappa, alpha) and averages the loads over the last average_m.
  PointLoads roll(double kappa, double alpha_rad) {
    const double V = P_.speed_mps;
    rim_.yaw_rad = -alpha_rad;
    rim_.v_W = Eigen::Vector3d(V, 0.0, 0.0);
    rim_.omega_radps = (1.0 + kappa) * V / h_;
    PointLoads sum;
    for (long k = 0; k < settle_steps_; ++k) {
      const TyreOutput to = advance(kappa, alpha_rad);
      if (k >= settle_steps_ - avg_steps_) {
        sum.F_N += to.F_H;
        sum.Mz_Nm += to.M_H.z();
        sum.sinkage_m += to.sinkage_m;
      }
    }
    const double n = static_cast<double>(avg_steps_);
    sum.F_N /= n;
    sum.Mz_Nm /= n;
    sum.sinkage_m /= n;
    return sum;
  }

 private:
  // One step of rolling: the rim moved, the tyre evaluated and committed.
  TyreOutput advance(double kappa, double alpha_rad) {
    StepContext sc;
    sc.dt_s = P_.dt_s;
    sc.step = ++step_;
    sc.t_s = static_cast<double>(step_) * P_.dt_s;
    rim_.p_W += P_.dt_s * rim_.v_W;
    rim_.phi_rad += P_.dt_s * rim_.omega_radps;
    TyreOutput to;
    if (on_soil_) carry_load_on_soil(sc, to);
    tyre_.evaluate(rim_, ground_, sc, to, nullptr);
    tyre_.commit(rim_, ground_, sc);
    if (!to.F_H.allFinite() || !std::isfinite(to.M_H.z())) {
      std::ostringstream m;
      m << "slip sweep: non-finite tyre force (law " << law_ << ", kappa " << kappa << ", alpha "
        << alpha_rad / kDeg << " deg)";
      throw std::runtime_error(m.str());
    }
    return to;
  }

  // On soil the hub height is free: Newton on z so that the tyre carries load_N (the
  // classic fixed-load curves of terramechanics; trial evaluations leave the soil
  // untouched).
  void carry_load_on_soil(const StepContext& sc, TyreOutput& to) {
    for (int it = 0; it < 20; ++it) {
      TyreJacobian J;
      tyre_.evaluate(rim_, ground_, sc, to, &J);
      const double r = to.F_W.z() - P_.load_N;
      if (std::abs(r) <= 1e-6 * P_.load_N) break;
      const double kz = J.valid && J.dQ_dq(2, 2) < 0.0 ? J.dQ_dq(2, 2) : -1e5;
      rim_.p_W.z() -= std::clamp(r / kz, -0.005, 0.005);
    }
  }

  TyreModel& tyre_;
  const contact::Ground& ground_;
  bool on_soil_;
  const SweepParams& P_;
  std::string law_;
  RimState rim_;
  double h_ = 0.0;  // hub height that carries the load (m)
  long settle_steps_ = 1, avg_steps_ = 1, step_ = 0;
};

// What a sweep reads from the document before it rolls anything.
struct SweepSetup {
  SweepParams P;
  std::unique_ptr<terrain::SoilGrid> soil;  // the first law's soil; null on rigid ground
  std::unique_ptr<contact::Ground> ground;
  std::string dir;  // output folder
};

// A slip-sweep file has no [scenario] section: only the option sets the limit.
terrain::MemoryBudget slip_sweep_budget(const SlipSweepOptions& opt) {
  terrain::MemoryBudget b = run_memory_budget(opt.max_memory_gb, 0.0, "");
  b.hint = "raise with --max-memory-gb";
  return b;
}

TyreBuildContext tyre_context(ScenarioDocument& d, const SlipSweepOptions& opt,
                              const SweepParams& P, terrain::SoilGrid* soil) {
  TyreBuildContext ctx;
  ctx.scenario_dir = opt.scenario_dir;
  ctx.dt_s = P.dt_s;
  ctx.document = &d;
  ctx.soil = soil;
  ctx.budget = slip_sweep_budget(opt);
  // Every point rolls settle_m onto the soil.
  ctx.travel_m = P.settle_m * static_cast<double>(P.kappa_points + P.alpha_points);
  ctx.travel_label = "settle_m × (kappa_points + alpha_points)";
  return ctx;
}

// The rows of slip_sweep.csv, held as text until the file is written.
void check_point_count(const SectionReader& s, const SweepParams& P, const SlipSweepOptions& opt) {
  terrain::SizeRequest r;
  r.context = s.file();
  r.count_text = s.key_label("laws") + " × (" + s.key_label("kappa_points") + " + " +
                 s.key_label("alpha_points") + ") = " + std::to_string(P.laws.size()) + " × (" +
                 std::to_string(P.kappa_points) + " + " + std::to_string(P.alpha_points) + ")";
  r.count = P.laws.size() * (static_cast<std::uint64_t>(P.kappa_points) +
                             static_cast<std::uint64_t>(P.alpha_points));
  r.unit = "points";
  r.unit_one = "point";
  r.total_bytes = kCsvBytesPerPoint * static_cast<double>(r.count);
  try {
    terrain::check_size(slip_sweep_budget(opt), r);
  } catch (const terrain::MemoryBudgetError& e) {
    rethrow_as_scenario_error(e);
  }
}

// Every section read and checked on the document itself (errors name the file).
SweepSetup read_setup(ScenarioDocument& doc, const SlipSweepOptions& opt) {
  SweepSetup su;
  SectionReader sw = doc.section("slip_sweep");
  su.P = read_sweep(sw);
  check_point_count(sw, su.P, opt);
  SectionReader gr = doc.section("ground");
  su.ground = make_ground(gr, opt.scenario_dir, &doc, &su.soil, nullptr, slip_sweep_budget(opt));
  gr.finish();
  SectionReader o = doc.section("output");
  su.dir = o.string("dir", "out");
  o.finish();
  if (!opt.out_dir.empty()) su.dir = opt.out_dir;
  const TyreBuildContext ctx = tyre_context(doc, opt, su.P, su.soil.get());
  SectionReader ty = doc.section("tyre");
  make_tyre(ty, ctx);
  ty.finish();
  doc.finish({"slip_sweep", "tyre", "ground", "soil", "friction", "output"});
  return su;
}

// One law's kappa and alpha sweeps as CSV rows; returns the number of rows.
long sweep_law(const ScenarioDocument& doc, const SlipSweepOptions& opt, SweepSetup& su,
               const std::string& law, std::ostream& csv) {
  const SweepParams& P = su.P;
  ScenarioDocument d = doc;
  d.apply_override("friction.law=\"" + law + "\"");
  // On soil every law starts on fresh soil (and each point rolls onto virgin soil).
  std::unique_ptr<terrain::SoilGrid> soil;
  if (su.soil) {
    SectionReader g2 = d.section("ground");
    su.ground = make_ground(g2, opt.scenario_dir, &d, &soil, nullptr, slip_sweep_budget(opt));
  }
  SectionReader ty = d.section("tyre");
  std::unique_ptr<TyreModel> tyre = make_tyre(ty, tyre_context(d, opt, P, soil.get()));
  PointRoller roller(*tyre, *su.ground, soil != nullptr, P, law);
  auto row = [&](const PointLoads& l) {
    csv << l.F_N.x() << "," << l.F_N.y() << "," << l.F_N.z() << "," << l.Mz_Nm << "," << l.sinkage_m
        << "\n";
  };
  for (int k = 0; k < P.kappa_points; ++k) {
    const double kappa = grid(P.kappa_min, P.kappa_max, P.kappa_points, k);
    csv << "kappa," << law << "," << kappa << ",0,";
    row(roller.roll(kappa, 0.0));
  }
  for (int k = 0; k < P.alpha_points; ++k) {
    const double a = grid(-P.alpha_max_deg, P.alpha_max_deg, P.alpha_points, k);
    csv << "alpha," << law << ",0," << a << ",";
    row(roller.roll(0.0, a * kDeg));
  }
  return static_cast<long>(P.kappa_points) + P.alpha_points;
}

}  // namespace

int run_slip_sweep(ScenarioDocument& doc, const SlipSweepOptions& opt, std::ostream& out,
                   std::ostream& err) {
  try {
    SweepSetup su = read_setup(doc, opt);
    std::filesystem::create_directories(su.dir);
    const std::string path = (std::filesystem::path(su.dir) / "slip_sweep.csv").string();
    PartialFile file(path);
    std::ostringstream csv;
    csv << "sweep,law,kappa,alpha_deg,Fx_N,Fy_N,Fz_N,Mz_Nm,sinkage_m\n" << std::setprecision(10);
    long rows = 0;
    for (const std::string& law : su.P.laws) rows += sweep_law(doc, opt, su, law, csv);
    file.write(csv.str());
    file.commit();
    out << "beamtire slip-sweep: " << su.P.laws.size() << " law(s), load " << su.P.load_N
        << " N, speed " << su.P.speed_mps << " m/s; " << rows << " points in " << path << "\n";
    return 0;
  } catch (const ScenarioError& e) {
    err << "beamtire: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "beamtire: slip sweep failed: " << e.what() << "\n";
    return 1;
  }
}

void register_slip_sweep_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string scenario, out_dir;
    std::vector<std::string> sets;
    double max_memory_gb = 0.0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "slip-sweep",
      "Steady-state F_x(kappa) and F_y(alpha) curves at a fixed load for each friction law "
      "([slip_sweep] section, e.g. examples/slip_sweep.toml); writes OUT/slip_sweep.csv.");
  c->add_option("scenario", a->scenario, "Scenario file (TOML)")->required();
  c->add_option("--out,-o", a->out_dir, "Output directory (default: [output] dir)");
  c->add_option("--set,-s", a->sets, "Override a scenario key (repeatable)")->take_all();
  c->add_option("--max-memory-gb", a->max_memory_gb,
                "Memory limit (GiB) for the sizes the file asks for (default: the machine's "
                "physical memory)")
      ->check(CLI::PositiveNumber);
  c->callback([a, &exit_code]() {
    try {
      ScenarioDocument doc = ScenarioDocument::from_file(a->scenario);
      for (const std::string& s : a->sets) doc.apply_override(s);
      SlipSweepOptions opt;
      opt.out_dir = a->out_dir;
      opt.max_memory_gb = a->max_memory_gb;
      opt.scenario_dir = std::filesystem::path(a->scenario).parent_path().string();
      exit_code = run_slip_sweep(doc, opt, std::cout, std::cerr);
    } catch (const ScenarioError& e) {
      std::cerr << "beamtire: error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace bt::engine

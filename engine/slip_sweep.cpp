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
#include "engine/tyre_factory.h"

namespace bt::engine {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct SweepParams {
  std::vector<std::string> laws;
  double load_N = 3000.0;
  double speed_mps = 1.0;
  double kappa_min = -0.5, kappa_max = 0.5;
  int kappa_points = 21;
  double alpha_max_deg = 10.0;
  int alpha_points = 21;
  double camber_deg = 0.0;
  double dt_s = 0.002;
  double settle_m = 0.5;
  double average_m = 0.1;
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

}  // namespace

int run_slip_sweep(ScenarioDocument& doc, const SlipSweepOptions& opt, std::ostream& out,
                   std::ostream& err) {
  try {
    SectionReader sw = doc.section("slip_sweep");
    const SweepParams P = read_sweep(sw);
    SectionReader gr = doc.section("ground");
    std::unique_ptr<terrain::SoilGrid> soil0;
    std::unique_ptr<contact::Ground> ground = make_ground(gr, opt.scenario_dir, &doc, &soil0);
    gr.finish();
    SectionReader o = doc.section("output");
    std::string dir = o.string("dir", "out");
    o.finish();
    if (!opt.out_dir.empty()) dir = opt.out_dir;

    // Validate [tyre] and [friction] once on the document itself (errors name the file).
    {
      TyreBuildContext ctx;
      ctx.scenario_dir = opt.scenario_dir;
      ctx.dt_s = P.dt_s;
      ctx.document = &doc;
      ctx.soil = soil0.get();
      SectionReader ty = doc.section("tyre");
      make_tyre(ty, ctx);
      ty.finish();
    }
    doc.finish({"slip_sweep", "tyre", "ground", "soil", "friction", "output"});

    std::filesystem::create_directories(dir);
    const std::string path = (std::filesystem::path(dir) / "slip_sweep.csv").string();
    std::ofstream csv(path);
    if (!csv) throw std::runtime_error("cannot write " + path);
    csv << "sweep,law,kappa,alpha_deg,Fx_N,Fy_N,Fz_N,Mz_Nm,sinkage_m\n" << std::setprecision(10);

    const double V = P.speed_mps;
    const long settle_steps = std::max(1L, std::lround(P.settle_m / (V * P.dt_s)));
    const long avg_steps =
        std::max(1L, std::min(settle_steps, std::lround(P.average_m / (V * P.dt_s))));
    long rows = 0;
    for (const std::string& law : P.laws) {
      ScenarioDocument d = doc;
      d.apply_override("friction.law=\"" + law + "\"");
      TyreBuildContext ctx;
      ctx.scenario_dir = opt.scenario_dir;
      ctx.dt_s = P.dt_s;
      ctx.document = &d;
      // On soil every law starts on fresh soil (and each point rolls onto virgin soil).
      std::unique_ptr<terrain::SoilGrid> soil;
      if (soil0) {
        SectionReader g2 = d.section("ground");
        ground = make_ground(g2, opt.scenario_dir, &d, &soil);
      }
      ctx.soil = soil.get();
      SectionReader ty = d.section("tyre");
      std::unique_ptr<TyreModel> tyre = make_tyre(ty, ctx);

      RimState rim;
      rim.camber_rad = P.camber_deg * kDeg;
      const double h = height_for_load(*tyre, *ground, rim, P.load_N, 0.3);
      rim.p_W = Eigen::Vector3d(0.0, 0.0, h);
      long step = 0;
      // Rolls at (kappa, alpha) and returns the averaged TYDEX-W loads.
      auto point = [&](double kappa, double alpha) {
        rim.yaw_rad = -alpha;
        rim.v_W = Eigen::Vector3d(V, 0.0, 0.0);
        rim.omega_radps = (1.0 + kappa) * V / h;
        Eigen::Vector3d F = Eigen::Vector3d::Zero();
        double Mz = 0.0, sink = 0.0;
        for (long k = 0; k < settle_steps; ++k) {
          StepContext sc;
          sc.dt_s = P.dt_s;
          sc.step = ++step;
          sc.t_s = static_cast<double>(step) * P.dt_s;
          rim.p_W += P.dt_s * rim.v_W;
          rim.phi_rad += P.dt_s * rim.omega_radps;
          TyreOutput to;
          if (soil) {
            // On soil the hub height is free: Newton on z so that the tyre carries load_N
            // (the classic fixed-load curves of terramechanics; trial evaluations leave
            // the soil untouched).
            for (int it = 0; it < 20; ++it) {
              TyreJacobian J;
              tyre->evaluate(rim, *ground, sc, to, &J);
              const double r = to.F_W.z() - P.load_N;
              if (std::abs(r) <= 1e-6 * P.load_N) break;
              const double kz = J.valid && J.dQ_dq(2, 2) < 0.0 ? J.dQ_dq(2, 2) : -1e5;
              rim.p_W.z() -= std::clamp(r / kz, -0.005, 0.005);
            }
          }
          tyre->evaluate(rim, *ground, sc, to, nullptr);
          tyre->commit(rim, *ground, sc);
          if (!to.F_H.allFinite() || !std::isfinite(to.M_H.z())) {
            std::ostringstream m;
            m << "slip sweep: non-finite tyre force (law " << law << ", kappa " << kappa
              << ", alpha " << alpha / kDeg << " deg)";
            throw std::runtime_error(m.str());
          }
          if (k >= settle_steps - avg_steps) {
            F += to.F_H;
            Mz += to.M_H.z();
            sink += to.sinkage_m;
          }
        }
        F /= static_cast<double>(avg_steps);
        Mz /= static_cast<double>(avg_steps);
        sink /= static_cast<double>(avg_steps);
        csv << F.x() << "," << F.y() << "," << F.z() << "," << Mz << "," << sink << "\n";
        ++rows;
      };
      for (int k = 0; k < P.kappa_points; ++k) {
        const double kappa = grid(P.kappa_min, P.kappa_max, P.kappa_points, k);
        csv << "kappa," << law << "," << kappa << ",0,";
        point(kappa, 0.0);
      }
      for (int k = 0; k < P.alpha_points; ++k) {
        const double a = grid(-P.alpha_max_deg, P.alpha_max_deg, P.alpha_points, k);
        csv << "alpha," << law << ",0," << a << ",";
        point(0.0, a * kDeg);
      }
    }
    out << "beamtire slip-sweep: " << P.laws.size() << " law(s), load " << P.load_N << " N, speed "
        << V << " m/s; " << rows << " points in " << path << "\n";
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
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "slip-sweep",
      "Steady-state F_x(kappa) and F_y(alpha) curves at a fixed load for each friction law "
      "([slip_sweep] section, e.g. examples/slip_sweep.toml); writes OUT/slip_sweep.csv.");
  c->add_option("scenario", a->scenario, "Scenario file (TOML)")->required();
  c->add_option("--out,-o", a->out_dir, "Output directory (default: [output] dir)");
  c->add_option("--set,-s", a->sets, "Override a scenario key (repeatable)")->take_all();
  c->callback([a, &exit_code]() {
    try {
      ScenarioDocument doc = ScenarioDocument::from_file(a->scenario);
      for (const std::string& s : a->sets) doc.apply_override(s);
      SlipSweepOptions opt;
      opt.out_dir = a->out_dir;
      opt.scenario_dir = std::filesystem::path(a->scenario).parent_path().string();
      exit_code = run_slip_sweep(doc, opt, std::cout, std::cerr);
    } catch (const ScenarioError& e) {
      std::cerr << "beamtire: error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace bt::engine

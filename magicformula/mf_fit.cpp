#include "magicformula/mf_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <set>

namespace bt::mf {
namespace {

// What variation of the data a coefficient describes; it is fitted only when the
// data has it.
enum Needs : unsigned { kAlways = 0, kLoad = 1, kCamber = 2, kPressure = 4 };

struct Coef {
  const char* name;
  unsigned needs;
};

// Versions a coefficient belongs to.
enum Versions : unsigned { k52 = 1, k6x = 2, kAll = 3 };
struct GroupCoef {
  Coef c;
  unsigned versions;
};

struct GroupDef {
  const char* name;
  MfChannel channel;
  bool combined;  // rows with both slips (else: pure slip of this channel's kind)
  std::vector<GroupCoef> coefs;
};

const std::vector<GroupDef>& group_defs() {
  static const std::vector<GroupDef> g = {
      {"Fx0",
       MfChannel::fx,
       false,
       {{{"PCX1", kAlways}, kAll},
        {{"PDX1", kAlways}, kAll},
        {{"PDX2", kLoad}, kAll},
        {{"PDX3", kCamber}, kAll},
        {{"PEX1", kAlways}, kAll},
        {{"PEX2", kLoad}, kAll},
        {{"PEX3", kLoad}, kAll},
        {{"PEX4", kAlways}, kAll},
        {{"PKX1", kAlways}, kAll},
        {{"PKX2", kLoad}, kAll},
        {{"PKX3", kLoad}, kAll},
        {{"PHX1", kAlways}, kAll},
        {{"PHX2", kLoad}, kAll},
        {{"PVX1", kAlways}, kAll},
        {{"PVX2", kLoad}, kAll},
        {{"PPX1", kPressure}, k6x},
        {{"PPX2", kPressure}, k6x},
        {{"PPX3", kPressure}, k6x},
        {{"PPX4", kPressure}, k6x}}},
      {"Fy0",
       MfChannel::fy,
       false,
       {{{"PCY1", kAlways}, kAll},
        {{"PDY1", kAlways}, kAll},
        {{"PDY2", kLoad}, kAll},
        {{"PDY3", kCamber}, kAll},
        {{"PEY1", kAlways}, kAll},
        {{"PEY2", kLoad}, kAll},
        {{"PEY3", kAlways}, kAll},
        {{"PEY4", kCamber}, kAll},
        {{"PEY5", kCamber}, k6x},
        {{"PKY1", kAlways}, kAll},
        {{"PKY2", kLoad}, kAll},
        {{"PKY3", kCamber}, kAll},
        {{"PKY4", kLoad}, k6x},
        {{"PKY5", kCamber}, k6x},
        {{"PKY6", kCamber}, k6x},
        {{"PKY7", kCamber | kLoad}, k6x},
        {{"PHY1", kAlways}, kAll},
        {{"PHY2", kLoad}, kAll},
        {{"PHY3", kCamber}, k52},
        {{"PVY1", kAlways}, kAll},
        {{"PVY2", kLoad}, kAll},
        {{"PVY3", kCamber}, kAll},
        {{"PVY4", kCamber | kLoad}, kAll},
        {{"PPY1", kPressure}, k6x},
        {{"PPY2", kPressure}, k6x},
        {{"PPY3", kPressure}, k6x},
        {{"PPY4", kPressure}, k6x},
        {{"PPY5", kPressure | kCamber}, k6x}}},
      {"Mz0",
       MfChannel::mz,
       false,
       {{{"QBZ1", kAlways}, kAll},
        {{"QBZ2", kLoad}, kAll},
        {{"QBZ3", kLoad}, kAll},
        {{"QBZ4", kCamber}, kAll},
        {{"QBZ5", kCamber}, kAll},
        {{"QBZ9", kAlways}, k52},
        {{"QBZ10", kAlways}, kAll},
        {{"QCZ1", kAlways}, kAll},
        {{"QDZ1", kAlways}, kAll},
        {{"QDZ2", kLoad}, kAll},
        {{"QDZ3", kCamber}, kAll},
        {{"QDZ4", kCamber}, kAll},
        {{"QDZ6", kAlways}, kAll},
        {{"QDZ7", kLoad}, kAll},
        {{"QDZ8", kCamber}, kAll},
        {{"QDZ9", kCamber | kLoad}, kAll},
        {{"QDZ10", kCamber}, k6x},
        {{"QDZ11", kCamber | kLoad}, k6x},
        {{"QEZ1", kAlways}, kAll},
        {{"QEZ2", kLoad}, kAll},
        {{"QEZ3", kLoad}, kAll},
        {{"QEZ4", kAlways}, kAll},
        {{"QEZ5", kCamber}, kAll},
        {{"QHZ1", kAlways}, kAll},
        {{"QHZ2", kLoad}, kAll},
        {{"QHZ3", kCamber}, kAll},
        {{"QHZ4", kCamber | kLoad}, kAll},
        {{"PPZ1", kPressure}, k6x},
        {{"PPZ2", kPressure | kCamber}, k6x}}},
      {"Mx",
       MfChannel::mx,
       false,
       {{{"QSX1", kAlways}, kAll},
        {{"QSX2", kCamber}, kAll},
        {{"QSX3", kAlways}, kAll},
        {{"QSX4", kAlways}, k6x},
        {{"QSX5", kLoad}, k6x},
        {{"QSX6", kLoad}, k6x},
        {{"QSX7", kCamber}, k6x},
        {{"QSX8", kAlways}, k6x},
        {{"QSX9", kAlways}, k6x},
        {{"QSX10", kCamber}, k6x},
        {{"QSX11", kCamber | kLoad}, k6x},
        {{"QSX12", kCamber}, k6x},
        {{"QSX13", kAlways}, k6x},
        {{"QSX14", kCamber}, k6x},
        {{"PPMX1", kCamber | kPressure}, k6x}}},
      {"Fx combined",
       MfChannel::fx,
       true,
       {{{"RBX1", kAlways}, kAll},
        {{"RBX2", kAlways}, kAll},
        {{"RBX3", kCamber}, k6x},
        {{"RCX1", kAlways}, kAll},
        {{"REX1", kAlways}, kAll},
        {{"REX2", kLoad}, kAll},
        {{"RHX1", kAlways}, kAll}}},
      {"Fy combined",
       MfChannel::fy,
       true,
       {{{"RBY1", kAlways}, kAll},
        {{"RBY2", kAlways}, kAll},
        {{"RBY3", kAlways}, kAll},
        {{"RBY4", kCamber}, k6x},
        {{"RCY1", kAlways}, kAll},
        {{"REY1", kAlways}, kAll},
        {{"REY2", kLoad}, kAll},
        {{"RHY1", kAlways}, kAll},
        {{"RHY2", kLoad}, kAll},
        {{"RVY1", kAlways}, kAll},
        {{"RVY2", kLoad}, kAll},
        {{"RVY3", kCamber}, kAll},
        {{"RVY4", kAlways}, kAll},
        {{"RVY5", kAlways}, kAll},
        {{"RVY6", kAlways}, kAll}}},
      {"Mz combined",
       MfChannel::mz,
       true,
       {{{"SSZ1", kAlways}, kAll},
        {{"SSZ2", kAlways}, kAll},
        {{"SSZ3", kCamber}, kAll},
        {{"SSZ4", kCamber | kLoad}, kAll}}},
  };
  return g;
}

// Physical bounds. Shape factors keep the curve's character (C in (1, 2) for forces,
// the classic range), curvatures E <= 1 (E > 1 folds the curve back), peak friction
// and the combined-slip slopes keep their sign, PKY2 stays a positive load ratio.
struct Bound {
  double lo, hi;
};
bool bound_of(const std::string& n, double start, Bound& b) {
  const double inf = std::numeric_limits<double>::infinity();
  if (n == "PCX1" || n == "PCY1") return b = {1.0, 2.0}, true;
  if (n == "QCZ1") return b = {0.5, 2.0}, true;
  if (n == "RCX1" || n == "RCY1") return b = {0.3, 2.0}, true;
  if (n == "PEX1" || n == "PEY1" || n == "QEZ1" || n == "REX1" || n == "REY1")
    return b = {-inf, 1.0}, true;
  if (n == "PDX1" || n == "PDY1") {
    return start >= 0.0 ? (b = {0.05, 5.0}, true) : (b = {-5.0, -0.05}, true);
  }
  if (n == "PKX1") return start >= 0.0 ? (b = {0.0, 500.0}, true) : (b = {-500.0, 0.0}, true);
  if (n == "PKY1") return start >= 0.0 ? (b = {0.0, 500.0}, true) : (b = {-500.0, 0.0}, true);
  if (n == "PKY2") return b = {0.05, 20.0}, true;
  if (n == "PKY4") return b = {1.05, 4.0}, true;
  if (n == "RBX1" || n == "RBY1") return b = {0.0, 500.0}, true;
  return false;
}

std::vector<double MfParams::*> field_pointers(const std::vector<std::string>& names) {
  std::vector<double MfParams::*> f;
  for (const auto& n : names) {
    for (const auto& info : MfParams::fields()) {
      if (n == info.name) {
        f.push_back(info.field);
        break;
      }
    }
  }
  return f;
}

// One measured value: (model - measured) / scale as a function of the group's
// coefficients. Numeric derivatives: the model is evaluated in double only.
struct PointResidual {
  const MfParams* base;
  const std::vector<double MfParams::*>* fields;
  const MfMeasurement* m;
  MfChannel channel;
  double inv_scale;
  bool operator()(double const* const* x, double* r) const {
    MfParams p = *base;
    for (std::size_t k = 0; k < fields->size(); ++k) p.*((*fields)[k]) = x[0][k];
    const MfModel model(std::move(p));
    const MfOutput o = model.evaluate_forces(m->in, MfOptions{});
    r[0] = (modelled(o, channel) - measured(*m, channel)) * inv_scale;
    return std::isfinite(r[0]);
  }
};

double rms_of(const MfParams& p, const std::vector<const MfMeasurement*>& rows, MfChannel c) {
  if (rows.empty()) return 0.0;
  const MfModel model(p);
  double s = 0.0;
  for (const auto* m : rows) {
    const double e = modelled(model.evaluate_forces(m->in, {}), c) - measured(*m, c);
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(rows.size()));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Does the data vary in x (beyond rounding)?
bool varies(const std::vector<const MfMeasurement*>& rows, double MfInput::*x, double tol) {
  if (rows.empty()) return false;
  double lo = rows[0]->in.*x, hi = lo;
  for (const auto* m : rows) {
    lo = std::min(lo, m->in.*x);
    hi = std::max(hi, m->in.*x);
  }
  return hi - lo > tol;
}

struct StageResult {
  int iterations = 0;
  std::string message;
  bool usable = false;
};

// One Levenberg-Marquardt solve of `names` (the rest of p fixed); p is updated.
StageResult solve_stage(MfParams& p, const std::vector<std::string>& names,
                        const std::vector<const MfMeasurement*>& rows, MfChannel channel,
                        double scale, const MfFitOptions& opt) {
  const auto fields = field_pointers(names);
  std::vector<double> x;
  for (auto f : fields) x.push_back(p.*f);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss loss(opt.huber_scale);
  for (const auto* m : rows) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<PointResidual>(
        new PointResidual{&p, &fields, m, channel, 1.0 / scale});
    cost->AddParameterBlock(static_cast<int>(x.size()));
    cost->SetNumResiduals(1);
    problem.AddResidualBlock(cost, &loss, x.data());
  }
  for (std::size_t k = 0; k < x.size(); ++k) {
    Bound b;
    if (bound_of(names[k], x[k], b)) {
      x[k] = std::clamp(x[k], b.lo, b.hi);
      const int i = static_cast<int>(k);
      if (std::isfinite(b.lo)) problem.SetParameterLowerBound(x.data(), i, b.lo);
      if (std::isfinite(b.hi)) problem.SetParameterUpperBound(x.data(), i, b.hi);
    }
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-9;
  so.parameter_tolerance = 1e-9;
  so.minimizer_progress_to_stdout = opt.verbose;
  so.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  for (std::size_t k = 0; k < fields.size(); ++k) p.*fields[k] = x[k];
  return {static_cast<int>(sum.iterations.size()) - 1, sum.message, sum.IsSolutionUsable()};
}

// Start values of the main shape coefficients from one measured curve (Pacejka 2012,
// section 4.3.1): peak D = max |y|, slope K at zero slip, shape factor from the ratio
// of the force at the largest slip to the peak, C = 1 + (1 - (2/pi) asin(ya/D)),
// B = K/(C D), and the curvature from the slip xm of the peak,
// E = (B xm - tan(pi/(2C))) / (B xm - atan(B xm)). Points (x, y) of both signs of x.
struct Shape {
  double D = 0, K = 0, C = 0, E = 0;
  bool ok = false;
};
Shape shape_from_curve(std::vector<std::pair<double, double>> pts) {
  Shape s;
  if (pts.size() < 6) return s;
  double xmax = 0.0;
  for (const auto& [x, y] : pts) {
    if (std::abs(y) > s.D) s.D = std::abs(y);
    xmax = std::max(xmax, std::abs(x));
  }
  double xm = 0.0;
  for (const auto& [x, y] : pts)
    if (std::abs(y) == s.D) xm = std::abs(x);
  // Slope through the points well below the peak (odd part: shifts average out).
  double sxy = 0.0, sxx = 0.0;
  for (const auto& [x, y] : pts) {
    if (std::abs(x) > std::max(0.3 * xm, 1e-9) || x == 0.0) continue;
    sxy += x * y;
    sxx += x * x;
  }
  if (sxx <= 0.0 || s.D <= 0.0) return s;
  s.K = sxy / sxx;
  double ya = 0.0;
  int na = 0;
  for (const auto& [x, y] : pts) {
    if (std::abs(x) >= 0.9 * xmax) {
      ya += std::abs(y);
      ++na;
    }
  }
  ya /= std::max(na, 1);
  constexpr double kPi = 3.14159265358979323846;
  s.C = std::clamp(1.0 + (1.0 - (2.0 / kPi) * std::asin(std::clamp(ya / s.D, 0.0, 0.999))), 1.05,
                   1.95);
  const double B = std::abs(s.K) / (s.C * s.D);
  const double bx = B * xm;
  s.E = xm >= 0.95 * xmax || bx <= 0.0
            ? 0.0
            : std::clamp((bx - std::tan(kPi / (2.0 * s.C))) / (bx - std::atan(bx)), -5.0, 0.9);
  s.ok = std::isfinite(s.K) && std::isfinite(s.E);
  return s;
}

// Replaces the main coefficients of a pure-slip group by values read off the data
// (shape_from_curve; for Mz a coarse search of the trail shape), so that a generic
// start converges to the data's curve and not to a local minimum.
void data_start(MfParams& p, MfChannel c, const std::vector<const MfMeasurement*>& rows) {
  const double Fz = rows[0]->in.Fz_N;
  const double Fz0 = p.FNOMIN * p.LFZO;
  std::vector<std::pair<double, double>> pts;
  for (const auto* m : rows) {
    pts.emplace_back(c == MfChannel::fx ? m->in.kappa : m->in.alpha_rad, measured(*m, c));
  }
  if (c == MfChannel::fx || c == MfChannel::fy) {
    const Shape sh = shape_from_curve(pts);
    if (!sh.ok) return;
    if (c == MfChannel::fx) {
      p.PCX1 = sh.C;
      p.PDX1 = sh.D / Fz;
      p.PEX1 = sh.E;
      p.PKX1 = std::abs(sh.K) / Fz;
    } else {
      p.PCY1 = sh.C;
      p.PDY1 = sh.D / Fz;
      p.PEY1 = sh.E;
      const double f = std::sin(p.PKY4 * std::atan(Fz / (Fz0 * p.PKY2)));
      p.PKY1 = sh.K / (Fz0 * (f != 0.0 ? f : 1.0));
    }
    return;
  }
  if (c != MfChannel::mz) return;
  // Mz: a grid over the trail shape (QBZ1, QCZ1, QEZ1) with the peak trail from the
  // slopes at zero slip, t0 = -dMz/dFy; keep the best.
  double smz = 0.0, sfy = 0.0;
  for (const auto* m : rows) {
    if (std::abs(m->in.alpha_rad) > 0.03 || !std::isfinite(m->Fy_N)) continue;
    smz += m->in.alpha_rad * m->Mz_Nm;
    sfy += m->in.alpha_rad * m->Fy_N;
  }
  if (sfy != 0.0) {
    const double t0 = -smz / sfy;
    if (t0 > 0.0) p.QDZ1 = t0 * Fz0 / (Fz * p.UNLOADED_RADIUS);
  }
  MfParams best = p;
  double best_rms = rms_of(p, rows, c);
  for (double qb : {4.0, 7.0, 10.0, 14.0, 20.0}) {
    for (double qc : {1.05, 1.25, 1.5}) {
      for (double qe : {-3.0, -1.0, 0.0, 0.5}) {
        MfParams q = p;
        q.QBZ1 = qb;
        q.QCZ1 = qc;
        q.QEZ1 = qe;
        const double r = rms_of(q, rows, c);
        if (r < best_rms) {
          best_rms = r;
          best = q;
        }
      }
    }
  }
  p = best;
}

}  // namespace

const char* channel_name(MfChannel c) {
  switch (c) {
    case MfChannel::fx:
      return "Fx_N";
    case MfChannel::fy:
      return "Fy_N";
    case MfChannel::mz:
      return "Mz_Nm";
    case MfChannel::mx:
      return "Mx_Nm";
  }
  return "";
}

double measured(const MfMeasurement& m, MfChannel c) {
  switch (c) {
    case MfChannel::fx:
      return m.Fx_N;
    case MfChannel::fy:
      return m.Fy_N;
    case MfChannel::mz:
      return m.Mz_Nm;
    case MfChannel::mx:
      return m.Mx_Nm;
  }
  return kMfNoData;
}

double modelled(const MfOutput& o, MfChannel c) {
  switch (c) {
    case MfChannel::fx:
      return o.Fx_N;
    case MfChannel::fy:
      return o.Fy_N;
    case MfChannel::mz:
      return o.Mz_Nm;
    case MfChannel::mx:
      return o.Mx_Nm;
  }
  return kMfNoData;
}

MfParams without_ranges(MfParams p) {
  p.PRESMIN = p.FZMIN = p.KPUMIN = p.ALPMIN = p.CAMMIN = -kMfNoLimit;
  p.PRESMAX = p.FZMAX = p.KPUMAX = p.ALPMAX = p.CAMMAX = kMfNoLimit;
  return p;
}

MfParams default_start(MfVersion version, const std::vector<MfMeasurement>& data) {
  MfParams p;
  p.version = version;
  p.fittyp = version == MfVersion::mf52 ? 6 : (version == MfVersion::mf61 ? 61 : 62);
  std::vector<double> fz, pr, vx;
  double sxy = 0.0;  // sign of the cornering stiffness: sum of alpha * Fy at small alpha
  for (const auto& m : data) {
    fz.push_back(m.in.Fz_N);
    if (m.in.p_Pa > 0.0) pr.push_back(m.in.p_Pa);
    if (m.in.Vx_mps != 0.0) vx.push_back(std::abs(m.in.Vx_mps));
    if (std::isfinite(m.Fy_N) && std::abs(m.in.alpha_rad) < 0.05 && std::abs(m.in.kappa) < 1e-3)
      sxy += m.in.alpha_rad * m.Fy_N;
  }
  p.FNOMIN = std::max(median(fz), 1.0);
  p.NOMPRES = pr.empty() ? 2.0e5 : median(pr);
  p.INFLPRES = p.NOMPRES;
  p.LONGVL = vx.empty() ? 16.7 : median(vx);
  p.UNLOADED_RADIUS = 0.3;
  p.WIDTH = 0.2;
  p.ASPECT_RATIO = 0.55;
  p.RIM_RADIUS = 0.19;
  p.VERTICAL_STIFFNESS = 2.0e5;
  p.FREFF = 0.07;
  p.DREFF = 0.25;
  p.BREFF = 8.0;
  p.Q_FZ2 = 1e-4;
  // Generic coefficients of a passenger-car tyre (TNO sign convention).
  const std::pair<const char*, double> kStart[] = {
      {"PCX1", 1.6},  {"PDX1", 1.1},  {"PEX1", 0.2},  {"PKX1", 20.0}, {"PCY1", 1.4},
      {"PDY1", 1.0},  {"PEY1", -0.5}, {"PKY1", -15},  {"PKY2", 1.6},  {"PKY4", 2.0},
      {"QBZ1", 8.0},  {"QBZ10", 0.0}, {"QCZ1", 1.2},  {"QDZ1", 0.1},  {"QEZ1", -1.0},
      {"RBX1", 10.0}, {"RBX2", 8.0},  {"RCX1", 1.0},  {"RBY1", 8.0},  {"RBY2", 5.0},
      {"RCY1", 1.0},  {"RVY5", 1.9},  {"RVY6", 10.0}, {"QSY1", 0.01}, {"QBZ9", 10.0}};
  for (const auto& [k, v] : kStart) *p.find(k) = v;
  if (version != MfVersion::mf52) p.QBZ9 = 0.0;
  if (sxy > 0.0) p.PKY1 = -p.PKY1;
  return p;
}

namespace {

// The rows a group fits: pure slip the rows without the other slip; combined slip the rows
// with it (for Fx the alpha sweeps too, where Fx is Gxa Fx0 at kappa = 0; for Fy and Mz
// the kappa sweeps, where kappa alone gives side force and moment).
std::vector<const MfMeasurement*> group_rows(const std::vector<MfMeasurement>& data,
                                             const GroupDef& g, const MfFitOptions& opt) {
  std::vector<const MfMeasurement*> rows;
  for (const auto& m : data) {
    if (!std::isfinite(measured(m, g.channel))) continue;
    const bool has_k = std::abs(m.in.kappa) > opt.pure_slip_tol;
    const bool has_a = std::abs(m.in.alpha_rad) > opt.pure_slip_tol;
    const bool other = g.channel == MfChannel::fx ? has_a : has_k;
    if (g.combined == other) rows.push_back(&m);
  }
  return rows;
}

double largest_measured(const std::vector<const MfMeasurement*>& rows, MfChannel c) {
  double scale = 0.0;
  for (const auto* m : rows) scale = std::max(scale, std::abs(measured(*m, c)));
  return scale;
}

// FE_METHOD = 'YES' (kept from the start): no weighting functions; combined slip follows
// from the pure-slip curves, so the pure-slip coefficients of this channel are refined on
// every row of the channel (pure and combined).
void fit_friction_ellipse_group(MfParams& p, const GroupDef& g, unsigned vbit,
                                const std::vector<MfMeasurement>& data,
                                const std::vector<const MfMeasurement*>& rows,
                                const std::vector<MfFitGroup>& done, const MfFitOptions& opt,
                                MfFitGroup& rep) {
  const std::string pure = g.channel == MfChannel::fx ? "Fx0" : "Fy0";
  std::vector<std::string> names;
  for (const auto& gr : done)
    if (gr.name == pure) names = gr.coefficients;
  std::vector<const MfMeasurement*> all;
  for (const auto& m : data)
    if (std::isfinite(measured(m, g.channel))) all.push_back(&m);
  rep.coefficients = names;
  for (const auto& gc : g.coefs)
    if (gc.versions & vbit) rep.held.push_back(gc.c.name);
  rep.initial_rms = rms_of(p, rows, g.channel);
  if (!names.empty() && all.size() >= 2 * names.size() + 2) {
    const double scale = largest_measured(all, g.channel);
    MfParams q = p;
    const StageResult sr = solve_stage(q, names, all, g.channel, scale > 0 ? scale : 1.0, opt);
    if (rms_of(q, all, g.channel) < rms_of(p, all, g.channel)) p = q;
    rep.iterations = sr.iterations;
    rep.fitted = sr.usable;
    rep.termination =
        "FE_METHOD = 'YES': " + pure + " coefficients refined on all rows; " + sr.message;
  } else {
    rep.termination = "FE_METHOD = 'YES': no weighting functions to fit";
  }
  rep.final_rms = rms_of(p, rows, g.channel);
}

// Rows of each stage: stage 1 the load level nearest FNOMIN at the camber nearest 0 and the
// pressure nearest NOMPRES; stage 2 every load at that camber and pressure; stage 3 all rows.
std::array<std::vector<const MfMeasurement*>, 3> stage_row_sets(
    const MfParams& p, const std::vector<const MfMeasurement*>& rows) {
  auto nearest = [&](double MfInput::*f, double target) {
    double best = rows[0]->in.*f;
    for (const auto* m : rows)
      if (std::abs(m->in.*f - target) < std::abs(best - target)) best = m->in.*f;
    return best;
  };
  const double fz_ref = nearest(&MfInput::Fz_N, p.FNOMIN);
  const double g_ref = nearest(&MfInput::gamma_rad, 0.0);
  const double p_ref = nearest(&MfInput::p_Pa, p.NOMPRES);
  std::array<std::vector<const MfMeasurement*>, 3> stage_rows;
  for (const auto* m : rows) {
    const bool at_g = std::abs(m->in.gamma_rad - g_ref) <= 1e-3;
    const bool at_p = std::abs(m->in.p_Pa - p_ref) <= 0.02 * p_ref;
    const bool at_z = std::abs(m->in.Fz_N - fz_ref) <= 0.05 * fz_ref;
    if (at_g && at_p && at_z) stage_rows[0].push_back(m);
    if (at_g && at_p) stage_rows[1].push_back(m);
    stage_rows[2].push_back(m);
  }
  return stage_rows;
}

// One curve's shape plane has local minima (for forces: E against its limit 1 with C at
// its bound; for Mz: the residual-moment slope against the trail's curvature): restart
// from a few pairs and keep the best.
void restart_shape_plane(MfParams& p, MfChannel channel, const std::vector<std::string>& names,
                         const std::vector<const MfMeasurement*>& rows, double scale,
                         const MfFitOptions& opt, StageResult& sr) {
  const bool fx = channel == MfChannel::fx, fy = channel == MfChannel::fy;
  const char* cn = fx ? "PCX1" : fy ? "PCY1" : "QBZ10";
  const char* en = fx ? "PEX1" : fy ? "PEY1" : "QEZ1";
  const std::vector<double> c_values =
      fx || fy ? std::vector<double>{1.3, 1.6, 1.9} : std::vector<double>{0.0, 8.0, 20.0};
  const std::vector<double> e_values =
      fx || fy ? std::vector<double>{-1.0, 0.0, 0.6} : std::vector<double>{-3.0, -1.0, 0.0};
  double best = rms_of(p, rows, channel);
  const MfParams p0 = p;
  for (double c0 : c_values) {
    for (double e0 : e_values) {
      MfParams q = p0;
      *q.find(cn) = c0;
      *q.find(en) = e0;
      const StageResult r = solve_stage(q, names, rows, channel, scale, opt);
      const double e = rms_of(q, rows, channel);
      sr.iterations += r.iterations;
      if (e < best) {
        best = e;
        p = q;
        sr.message = r.message;
        sr.usable = r.usable;
      }
    }
  }
}

// Stages, as fitting is done by hand: the curve at nominal conditions first (the
// coefficients without a load, camber or pressure dependency), then with the load
// dependencies, then everything. Each stage starts from the previous one, which keeps a
// poor start away from the local minima a simultaneous fit of all falls into.
void fit_group_in_stages(MfParams& p, const GroupDef& g, unsigned vbit,
                         const std::vector<const MfMeasurement*>& rows, double scale,
                         const MfFitOptions& opt, MfFitGroup& rep) {
  const unsigned stage_needs[3] = {kAlways, kLoad, kLoad | kCamber | kPressure};
  // A stage with too few rows takes the next larger set.
  const auto stage_rows = stage_row_sets(p, rows);
  const MfParams group_start = p;
  if (opt.data_start && !g.combined && !stage_rows[0].empty())
    data_start(p, g.channel, stage_rows[0]);
  std::size_t done = 0;
  for (std::size_t st = 0; st < 3; ++st) {
    const unsigned allowed = stage_needs[st];
    std::vector<std::string> names;
    for (const auto& gc : g.coefs) {
      if (!(gc.versions & vbit) || (gc.c.needs & ~allowed) != 0) continue;
      if (std::find(rep.coefficients.begin(), rep.coefficients.end(), gc.c.name) !=
          rep.coefficients.end())
        names.push_back(gc.c.name);
    }
    if (names.empty() || (names.size() == done && st < 2)) continue;
    done = names.size();
    std::size_t use = st;
    while (use < 2 && stage_rows[use].size() < 2 * names.size() + 2) ++use;
    StageResult sr = solve_stage(p, names, stage_rows[use], g.channel, scale, opt);
    if (st == 0 && opt.data_start && !g.combined && g.channel != MfChannel::mx)
      restart_shape_plane(p, g.channel, names, stage_rows[use], scale, opt, sr);
    rep.iterations += sr.iterations;
    rep.termination = sr.message;
    rep.fitted = sr.usable;
  }
  if (!opt.data_start) {
    // From a start that already fits (a --start file), fitting the nominal curve first can
    // pull the other loads and cambers away: also solve every coefficient on every row from
    // the start, and keep the better result.
    MfParams q = group_start;
    const StageResult d = solve_stage(q, rep.coefficients, rows, g.channel, scale, opt);
    rep.iterations += d.iterations;
    if (rms_of(q, rows, g.channel) < rms_of(p, rows, g.channel)) {
      p = q;
      rep.termination = d.message;
      rep.fitted = d.usable;
    }
  }
}

// One group (a channel, pure or combined): the coefficients the data can determine are
// fitted, the others held at the start's values.
MfFitGroup fit_group(MfParams& p, const GroupDef& g, unsigned vbit,
                     const std::vector<MfMeasurement>& data, const std::vector<MfFitGroup>& done,
                     const MfFitOptions& opt) {
  MfFitGroup rep;
  rep.name = g.name;
  rep.channel = g.channel;
  const std::vector<const MfMeasurement*> rows = group_rows(data, g, opt);
  rep.points = rows.size();
  if (p.friction_ellipse && (g.channel == MfChannel::fx || g.channel == MfChannel::fy) &&
      g.combined) {
    fit_friction_ellipse_group(p, g, vbit, data, rows, done, opt, rep);
    return rep;
  }
  const bool vz = varies(rows, &MfInput::Fz_N, 0.05 * p.FNOMIN);
  const bool vg = varies(rows, &MfInput::gamma_rad, 1e-3);
  const bool vp = varies(rows, &MfInput::p_Pa, 0.02 * p.NOMPRES);
  for (const auto& gc : g.coefs) {
    if (!(gc.versions & vbit)) continue;
    const unsigned n = gc.c.needs;
    const bool ok = (!(n & kLoad) || vz) && (!(n & kCamber) || vg) && (!(n & kPressure) || vp);
    (ok ? rep.coefficients : rep.held).push_back(gc.c.name);
  }
  if (rows.size() < 2 * rep.coefficients.size() + 2) {
    rep.termination = rows.empty() ? "no data for this group"
                                   : "too few points (" + std::to_string(rows.size()) + ")";
    rep.held.insert(rep.held.end(), rep.coefficients.begin(), rep.coefficients.end());
    rep.coefficients.clear();
    rep.initial_rms = rep.final_rms = rms_of(p, rows, g.channel);
    return rep;
  }
  double scale = largest_measured(rows, g.channel);
  if (scale <= 0.0) scale = 1.0;
  rep.initial_rms = rms_of(p, rows, g.channel);
  fit_group_in_stages(p, g, vbit, rows, scale, opt, rep);
  rep.final_rms = rms_of(p, rows, g.channel);
  return rep;
}

// The fitted file: the start's ranges replaced by the data's.
MfParams fitted_file(const MfParams& p, const MfParams& start,
                     const std::vector<MfMeasurement>& data) {
  MfParams out = p;
  out.friction_ellipse = start.friction_ellipse;
  // USE_MODE of the fitted file: the start's dynamics and contact digits, but combined
  // slip without turn slip and not mirrored, as the coefficients were fitted.
  out.use_mode = start.use_mode;
  out.use_mode.slip = MfSlipForces::combined;
  out.use_mode.mirrored = false;
  if (start.use_mode.given) {
    const MfUseMode& u = start.use_mode;
    out.use_mode.value = std::abs(u.value) >= 100 ? u.dynamics * 100 + u.contact * 10 + 4
                                                  : (u.dynamics >= 2 ? 14 : 4);
  }
  if (!data.empty()) {
    auto range = [&](double MfInput::*f, double& lo, double& hi) {
      lo = hi = data[0].in.*f;
      for (const auto& m : data) {
        lo = std::min(lo, m.in.*f);
        hi = std::max(hi, m.in.*f);
      }
    };
    range(&MfInput::Fz_N, out.FZMIN, out.FZMAX);
    range(&MfInput::kappa, out.KPUMIN, out.KPUMAX);
    range(&MfInput::alpha_rad, out.ALPMIN, out.ALPMAX);
    range(&MfInput::gamma_rad, out.CAMMIN, out.CAMMAX);
    range(&MfInput::p_Pa, out.PRESMIN, out.PRESMAX);
  }
  return out;
}

}  // namespace

MfFitResult fit_mf(const std::vector<MfMeasurement>& data, const MfParams& start,
                   const MfFitOptions& opt) {
  MfFitResult res;
  MfParams p = without_ranges(start);
  const unsigned vbit = start.version == MfVersion::mf52 ? k52 : k6x;
  // A start with FE_METHOD = 'YES' keeps its friction ellipse: combined slip then follows
  // from the pure-slip curves and there are no weighting functions to fit.
  p.use_mode.slip = MfSlipForces::combined;
  p.use_mode.mirrored = false;
  for (const GroupDef& g : group_defs())
    res.groups.push_back(fit_group(p, g, vbit, data, res.groups, opt));
  res.params = fitted_file(p, start, data);
  return res;
}

std::vector<MfFitError> fit_errors(const std::vector<MfMeasurement>& data, const MfParams& p) {
  const MfModel model(without_ranges(p));
  // Load levels: sorted loads split where the gap exceeds 5 %.
  std::vector<double> loads;
  for (const auto& m : data) loads.push_back(m.in.Fz_N);
  std::sort(loads.begin(), loads.end());
  std::vector<double> level_lo;  // first load of each level
  for (std::size_t i = 0; i < loads.size(); ++i) {
    if (i == 0 || loads[i] > loads[i - 1] * 1.05) level_lo.push_back(loads[i]);
  }
  auto level_of = [&](double fz) {
    std::size_t l = 0;
    while (l + 1 < level_lo.size() && fz >= level_lo[l + 1]) ++l;
    return l;
  };
  std::vector<MfFitError> out;
  for (MfChannel c : {MfChannel::fx, MfChannel::fy, MfChannel::mz, MfChannel::mx}) {
    std::vector<MfFitError> lv(level_lo.size());
    std::vector<double> fzsum(level_lo.size(), 0.0);
    for (const auto& m : data) {
      const double y = measured(m, c);
      if (!std::isfinite(y)) continue;
      const std::size_t l = level_of(m.in.Fz_N);
      const double e = modelled(model.evaluate_forces(m.in, {}), c) - y;
      MfFitError& r = lv[l];
      r.channel = c;
      ++r.points;
      r.rms += e * e;
      r.max_abs = std::max(r.max_abs, std::abs(e));
      r.scale = std::max(r.scale, std::abs(y));
      fzsum[l] += m.in.Fz_N;
    }
    for (std::size_t l = 0; l < lv.size(); ++l) {
      if (lv[l].points == 0) continue;
      lv[l].rms = std::sqrt(lv[l].rms / static_cast<double>(lv[l].points));
      lv[l].load_N = fzsum[l] / static_cast<double>(lv[l].points);
      out.push_back(lv[l]);
    }
  }
  return out;
}

}  // namespace bt::mf

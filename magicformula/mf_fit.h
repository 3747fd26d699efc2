// Fitting Magic Formula coefficients to measured steady-state forces and moments
// (`beamtire mf-fit`). Nonlinear least squares with Ceres Solver: one residual per
// measured value, normalised by the channel's scale, under a Huber loss (so outliers
// of real test data do not pull the curves), with bounds where a coefficient has a
// physical limit (shape factors C, curvatures E <= 1, peak friction > 0, ...).
//
// The coefficient groups are fitted in the order a tyre engineer fits them, each with
// the earlier ones fixed:
//   F_x0  PCX1 PDX* PEX* PKX* PHX* PVX*  (+PPX1-4 with several pressures)
//   F_y0  PCY1 PDY* PEY* PKY* PHY* PVY*  (+PPY1-5)
//   M_z0  QBZ* QCZ1 QDZ* QEZ* QHZ*       (+PPZ1-2)
//   M_x   QSX* (5.2: QSX1-3)             (+PPMX1); from a generic start only the
//         terms linear in QSX (QSX1-3, 12-14) can move: the sine term needs a start
//   F_x combined  RBX* RCX1 REX* RHX1
//   F_y combined  RBY* RCY1 REY* RHY* RVY*
//   M_z combined  SSZ*
// Pure-slip groups use the rows without the other slip, combined groups the rows with
// the other slip (a kappa sweep at alpha = 0 is combined slip for Fy and Mz). A coefficient that
// describes a variation the data does not contain (a load, camber or pressure dependency of data at
// one load, camber or pressure) is left at its start value rather than fitted to noise.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "magicformula/mf_model.h"

namespace bt::mf {

constexpr double kMfNoData = std::numeric_limits<double>::quiet_NaN();

// One measured operating point. Channels not measured are NaN.
struct MfMeasurement {
  MfInput in;  // Fz, kappa, alpha, gamma, Vx, p (turn slip and spin not used)
  double Fx_N = kMfNoData, Fy_N = kMfNoData, Mz_Nm = kMfNoData, Mx_Nm = kMfNoData;
};

enum class MfChannel { fx, fy, mz, mx };
const char* channel_name(MfChannel c);  // "Fx_N", "Fy_N", "Mz_Nm", "Mx_Nm"
double measured(const MfMeasurement& m, MfChannel c);
double modelled(const MfOutput& o, MfChannel c);

struct MfFitOptions {
  int max_iterations = 100;     // Levenberg-Marquardt iterations per group
  double huber_scale = 0.05;    // Huber threshold, as a fraction of the channel scale
  double pure_slip_tol = 1e-3;  // |alpha| (rad) or |kappa| below this counts as zero
  bool verbose = false;         // Ceres progress to stdout
  // Replace the start's main shape coefficients (C, D, E, K of Fx0 and Fy0; the trail
  // of Mz0) by values read off the nominal-load curve before fitting: for generic
  // starts (no --start file).
  bool data_start = false;
};

// How one group went.
struct MfFitGroup {
  std::string name;                           // "Fx0", "Fy0", "Mz0", "Fx combined", "Fy combined"
  MfChannel channel = MfChannel::fx;          // the channel its residuals are built from
  std::vector<std::string> coefficients;      // fitted
  std::vector<std::string> held;              // in the group, held (no variation in the data)
  std::size_t points = 0;                     // rows used
  double initial_rms = 0.0, final_rms = 0.0;  // (channel unit) before / after
  int iterations = 0;
  std::string termination;  // Ceres's message, or why the group was skipped
  bool fitted = false;
};

struct MfFitResult {
  MfParams params;  // the start with the fitted coefficients
  std::vector<MfFitGroup> groups;
};

// Generic start values for `version` (passenger-car magnitudes, TNO sign convention)
// with FNOMIN, NOMPRES, LONGVL from the data's medians and the sign of the cornering
// stiffness from the data. UNLOADED_RADIUS = 0.3 m unless the data says otherwise:
// only the scaling of the Mz coefficients depends on it.
MfParams default_start(MfVersion version, const std::vector<MfMeasurement>& data);

// Fits `start` to the data (see the header comment). The returned parameters carry the
// data's ranges as the [*_RANGE] limits.
MfFitResult fit_mf(const std::vector<MfMeasurement>& data, const MfParams& start,
                   const MfFitOptions& opt = {});

// Errors of a parameter set against the data, per channel and per load level (loads
// within 5 % of each other are one level).
struct MfFitError {
  MfChannel channel = MfChannel::fx;
  double load_N = 0.0;  // mean load of the level
  std::size_t points = 0;
  double rms = 0.0, max_abs = 0.0;  // (channel unit)
  double scale = 0.0;               // max |measured| at this level (for % figures)
};
std::vector<MfFitError> fit_errors(const std::vector<MfMeasurement>& data, const MfParams& p);

// The options every fit evaluation uses: limits on (E <= 1) but the inputs never
// clamped to the ranges (the ranges of a start file must not hide data).
MfParams without_ranges(MfParams p);

}  // namespace bt::mf

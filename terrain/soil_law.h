// The normal pressure of one soil column (docs/soil.md), as in Chrono's SCM (Krenn &
// Hirzinger 2009): with s the sinkage below the undisturbed surface and s_p the
// column's plastic sinkage (where an unloaded column rests),
//
//     p(s) = max(0, min(K_e (s - s_p), k s^n)),   k = k_c / b + k_phi,
//
// the elastic trial K_e (s - s_p) capped by the Bekker-Wong yield pressure k s^n. On
// virgin soil (s_p = 0) loading follows k s^n (exactly, once K_e s exceeds k s^n:
// below a sinkage (K_e / k)^(1/(n-1)) for n < 1, ~1e-7 m for real soils); unloading and
// reloading below the largest sinkage reached run along the elastic line of slope K_e,
// which meets the virgin curve again at that largest sinkage (s_p is moved there). The
// plastic sinkage left after unloading is the rut.
//
// A heap (bulldozing: s_p < 0, the column's surface above the undisturbed one) is loose
// soil: it loads like virgin soil from its own surface, the yield pressure taking the
// sinkage below the heap's top, k (s - s_p)^n, until the column is pressed back to the
// undisturbed level (s_p = 0, where the two forms meet). With s_p >= 0 the law is the one
// above, bit for bit.
#pragma once

#include <algorithm>
#include <cmath>

namespace bt::terrain {

struct ColumnPressure {
  double p_Pa = 0.0;     // pressure
  double dp_ds = 0.0;    // (Pa/m) slope with respect to the sinkage
  bool plastic = false;  // on the Bekker (yield) branch: loading moves s_p down
};

// k: Bekker stiffness (N/m^(n+2)); ke: K_e (Pa/m).
inline ColumnPressure column_pressure(double s_m, double s_plastic_m, double k, double n,
                                      double ke) {
  ColumnPressure c;
  if (!(s_m > s_plastic_m)) return c;
  const double elastic = ke * (s_m - s_plastic_m);
  // Sinkage below the column's loose top (the heap's, else the undisturbed surface).
  const double s_yield_m = s_plastic_m < 0.0 ? s_m - s_plastic_m : s_m;
  const double sn = std::pow(s_yield_m, n);
  const double yield = k * sn;
  if (yield < elastic) {
    c.p_Pa = yield;
    c.dp_ds = n * yield / s_yield_m;
    c.plastic = true;
  } else {
    c.p_Pa = elastic;
    c.dp_ds = ke;
  }
  return c;
}

// A sinkage up to which a column with plastic sinkage s_p > 0 is certainly on its
// elastic branch (K_e (s - s_p) < k s^n), so its pressure there needs no pow; s_p when
// none can be certified (virgin soil, a heap, or a state the check rejects). The elastic
// line meets the yield curve at s* = s_p + k s*^n / K_e. s_guess estimates s* (the
// column's largest sinkage, where its s_p was set); failing that, the fixed point from
// s_p, which converges from below by the factor n k s^(n-1) / K_e per pass. The bound
// is taken a little below the estimate and then certified: f(s) = k s^n - K_e (s - s_p)
// is positive at s_p; for n <= 1 f is concave, so f > 0 at the bound keeps it positive
// on the whole interval; for n > 1 f is convex, and f' <= 0 at the bound makes it
// decreasing there as well.
inline double elastic_limit_m(double s_plastic_m, double s_guess_m, double k, double n, double ke) {
  if (!(s_plastic_m > 0.0) || !(k > 0.0) || !(ke > 0.0)) return s_plastic_m;
  auto certified = [&](double bound) {
    const double yield = k * std::pow(bound, n), elastic = ke * (bound - s_plastic_m);
    // A margin well above round-off: evaluations below the bound compare the same way.
    return yield > elastic * (1.0 + 1e-9) && (n <= 1.0 || n * yield / bound <= ke);
  };
  // The stored largest sinkage and s_p are single precision (1e-7 relative): 1e-3 of
  // the elastic range below the estimate clears that.
  const double margin = 1.0 - 1e-3;
  if (s_guess_m > s_plastic_m) {
    const double bound = s_plastic_m + (s_guess_m - s_plastic_m) * margin;
    if (certified(bound)) return bound;
  }
  double s = s_plastic_m;
  for (int it = 0; it < 4; ++it) s = s_plastic_m + k * std::pow(s, n) / ke;
  const double bound = s_plastic_m + (s - s_plastic_m) * margin;
  return certified(bound) ? bound : s_plastic_m;
}

// column_pressure with the elastic branch taken without pow below s_elastic_m (from
// elastic_limit_m for the same s_p, k, n, K_e): the same result, bit for bit.
inline ColumnPressure column_pressure_fast(double s_m, double s_plastic_m, double s_elastic_m,
                                           double k, double n, double ke) {
  if (s_m > s_plastic_m && s_m <= s_elastic_m) {
    ColumnPressure c;
    c.p_Pa = ke * (s_m - s_plastic_m);
    c.dp_ds = ke;
    return c;
  }
  return column_pressure(s_m, s_plastic_m, k, n, ke);
}

// Plastic sinkage after a column was loaded to sinkage s on the yield branch with
// pressure p: the elastic line through (s, p) meets p = 0 there.
inline double plastic_sinkage_after(double s_m, double p_Pa, double ke) {
  return s_m - p_Pa / ke;
}

// Janosi-Hanamoto shear stress limit (Pa) at pressure p after shear displacement j.
inline double janosi_shear_Pa(double p_Pa, double j_m, double cohesion_Pa, double tan_phi,
                              double janosi_k_m) {
  return (cohesion_Pa + p_Pa * tan_phi) * (1.0 - std::exp(-std::abs(j_m) / janosi_k_m));
}

}  // namespace bt::terrain

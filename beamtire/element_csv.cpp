#include "beamtire/element_csv.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>

namespace bt::beamtire {

const char* element_csv_header() {
  return "step,t_s,i,j,x_m,y_m,z_m,u_theta_m,u_z_m,u_r_m,F_theta_N,F_z_N,F_r_N,Fx_world_N,Fy_world_"
         "N,"
         "Fz_world_N,px_world_m,py_world_m,pz_world_m,pressure_Pa,in_contact";
}

const char* element_csv_soil_columns() {
  return ",sinkage_m,shear_disp_m";
}

namespace {
// Fixed point with 9 decimals (1 nm, 1 nN), trailing zeros dropped: integer
// arithmetic only, several times faster than shortest round-trip floating formatting.
// Magnitudes beyond 9e9 (never physical here) and non-finite values fall back to
// std::to_chars.
// Two decimal digits per table entry: "00" "01" ... "99".
constexpr auto kPairs = [] {
  std::array<char, 200> t{};
  for (int k = 0; k < 100; ++k) {
    t[static_cast<std::size_t>(2 * k)] = static_cast<char>('0' + k / 10);
    t[static_cast<std::size_t>(2 * k + 1)] = static_cast<char>('0' + k % 10);
  }
  return t;
}();

// Needs 9 + 1 + 11 + 9 bytes at p at most (kRowMax reserves 26 per value).
inline char* put(char* p, char* end, double v) {
  if (!(std::abs(v) < 9e9)) return std::to_chars(p, end, v).ptr;
  // Rounded half away from zero (as std::llround, without the libm call).
  const double s = v * 1e9;
  long long q = static_cast<long long>(s < 0.0 ? s - 0.5 : s + 0.5);
  if (q == 0) {
    *p = '0';
    return p + 1;
  }
  if (q < 0) {
    *p++ = '-';
    q = -q;
  }
  const long long whole = q / 1000000000LL;
  auto frac = static_cast<unsigned>(q % 1000000000LL);
  p = std::to_chars(p, end, whole).ptr;
  if (frac == 0) return p;
  // All nine digits (the last one alone, then four pairs), then drop trailing zeros.
  char d[9];
  d[8] = static_cast<char>('0' + frac % 10);
  frac /= 10;
  for (int k = 3; k >= 0; --k) {
    std::memcpy(d + 2 * k, kPairs.data() + 2 * (frac % 100), 2);
    frac /= 100;
  }
  int digits = 9;
  while (d[digits - 1] == '0') --digits;
  *p++ = '.';
  std::memcpy(p, d, 9);
  return p + digits;
}
// Numeric columns between "i,j," and in_contact (element_csv_header()).
constexpr int kValues = 16;
inline char* put(char* p, char* end, long v) {
  return std::to_chars(p, end, v).ptr;
}
}  // namespace

void append_element_rows(const BeamTyre& tyre, std::string& buf, long step, double t_s,
                         bool contact_only) {
  // Row prefix "step,t," is the same for every row.
  char prefix[64];
  char* pe = put(prefix, prefix + sizeof prefix, step);
  *pe++ = ',';
  pe = std::to_chars(pe, prefix + sizeof prefix, t_s).ptr;
  *pe++ = ',';
  const std::size_t plen = static_cast<std::size_t>(pe - prefix);
  constexpr std::size_t kRowMax = 64 + 2 * 12 + (kValues + 2) * 26 + 4;

  const int n = tyre.size(), nl = tyre.n_lat();
  const bool soil = tyre.soil() != nullptr;
  // Rows are formatted into a fixed chunk and appended to buf in pieces: no
  // zero-filling of an over-sized buffer.
  char chunk[1 << 16];
  std::size_t at = 0;
  auto row = [&](int e) {
    if (at + plen + kRowMax > sizeof chunk) {
      buf.append(chunk, at);
      at = 0;
    }
    char* p = chunk + at;
    char* end = p + plen + kRowMax;
    std::copy_n(prefix, plen, p);
    p += plen;
    p = put(p, end, static_cast<long>(e / nl));
    *p++ = ',';
    p = put(p, end, static_cast<long>(e % nl));
    BeamTyre::ElementOut o;
    tyre.element_out(e, o);
    const double v[kValues] = {o.tip_W.x(), o.tip_W.y(), o.tip_W.z(), o.u[0],
                               o.u[1],      o.u[2],      o.F[0],      o.F[1],
                               o.F[2],      o.F_W.x(),   o.F_W.y(),   o.F_W.z(),
                               o.p_W.x(),   o.p_W.y(),   o.p_W.z(),   o.pressure_Pa};
    for (double d : v) {
      *p++ = ',';
      p = put(p, end, d);
    }
    *p++ = ',';
    *p++ = o.contact ? '1' : '0';
    if (soil) {
      for (double d : {o.sinkage_m, o.shear_disp_m}) {
        *p++ = ',';
        p = put(p, end, d);
      }
    }
    *p++ = '\n';
    at = static_cast<std::size_t>(p - chunk);
  };
  if (contact_only) {
    for (int e : tyre.contact_elements()) row(e);
  } else {
    for (int e = 0; e < n; ++e) row(e);
  }
  buf.append(chunk, at);
}

}  // namespace bt::beamtire

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "beamtire/beam_tyre.h"
#include "beamtire/parallel.h"

namespace bt::beamtire {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Is some angle alpha + 2 pi k inside [a, b]?
bool angle_in(double alpha, double a, double b) {
  return std::ceil((a - alpha) / kTwoPi) <= std::floor((b - alpha) / kTwoPi);
}
}  // namespace

contact::Aabb BeamTyre::sector_box(int a, int b, double phi_rad) const {
  const CandidateSet::Fan& f = cand_.fan;
  const int nc = p_.n_circ;
  const double r = f.r_m, cp = f.cp, sp = f.sp;
  // Bounding box of the sector's rays in the wheel plane: the hub and the arc of
  // tips at radius r between the first and last element angle. Point at angle psi:
  // r (cos psi, -sin psi) in (x_C, z_C).
  const double pa = kTwoPi * a / nc + phi_rad;
  const double pb = kTwoPi * (b - 1) / nc + phi_rad;
  const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b - 1);
  const double ca = lay_.cos0[ia] * cp - lay_.sin0[ia] * sp,
               sa = lay_.sin0[ia] * cp + lay_.cos0[ia] * sp;
  const double cb = lay_.cos0[ib] * cp - lay_.sin0[ib] * sp,
               sb = lay_.sin0[ib] * cp + lay_.cos0[ib] * sp;
  double xlo = std::min({0.0, r * ca, r * cb});
  double xhi = std::max({0.0, r * ca, r * cb});
  double zlo = std::min({0.0, -r * sa, -r * sb});
  double zhi = std::max({0.0, -r * sa, -r * sb});
  if (angle_in(0.0, pa, pb)) xhi = r;
  if (angle_in(std::numbers::pi, pa, pb)) xlo = -r;
  if (angle_in(0.5 * std::numbers::pi, pa, pb)) zlo = -r;
  if (angle_in(1.5 * std::numbers::pi, pa, pb)) zhi = r;
  // World box of that wheel-frame box: centre +- the half extents along |x_C|, |y_C|,
  // |z_C| (the pad below covers the rounding against its eight corners).
  const Eigen::Vector3d centre = f.p_W + (0.5 * (xlo + xhi)) * f.x_C + (0.5 * (zlo + zhi)) * f.z_C;
  const Eigen::Vector3d half = (0.5 * (xhi - xlo)) * f.x_C.cwiseAbs() +
                               (0.5 * p_.width_m) * f.y_C.cwiseAbs() +
                               (0.5 * (zhi - zlo)) * f.z_C.cwiseAbs();
  contact::Aabb box;
  box.lo_W = centre - half;
  box.hi_W = centre + half;
  const double pad = 1e-9 * (1.0 + r);
  box.lo_W.array() -= pad;
  box.hi_W.array() += pad;
  return box;
}

bool BeamTyre::seed_sectors(double phi_rad) {
  const int nc = p_.n_circ;
  std::vector<int>& st = cand_.sector_stack;
  st.clear();
  // Pushed in reverse: popped from column 0 up, so the rays (and the candidates) come in
  // increasing column order whichever way the ring was cut.
  const auto push = [&](int a, int b, int whole) {
    if (b > a) st.insert(st.end(), {a, b, whole});
  };
  if (p_.ray_window && !soil_ && cand_.win_len > 0) {
    // The last candidates' columns, grown by the columns the spin has carried past since
    // (the patch stays where the ground is while the columns turn) and one column for the
    // patch's own growth. Only the cost depends on it: a patch that outgrows the window
    // makes the sectors beside it touch, and they are split and cast as usual.
    const double turned = std::abs(phi_rad - cand_.win_phi_rad) * nc / kTwoPi;
    const double grow = std::ceil(std::min(turned, static_cast<double>(nc)) + 1.0);
    const long len = cand_.win_len + 2 * static_cast<long>(grow);
    if (len < nc) {
      const int s = static_cast<int>(((cand_.win_start - static_cast<long>(grow)) % nc + nc) % nc);
      const int e = s + static_cast<int>(len);  // may pass nc: then the window wraps
      if (e <= nc) {
        push(e, nc, 0);
        push(s, e, 1);
        push(0, s, 0);
      } else {
        push(s, nc, 1);
        push(e - nc, s, 0);
        push(0, e - nc, 1);
      }
      return true;
    }
  }
  const int top = std::min(nc, 8);
  for (int k = top - 1; k >= 0; --k)
    push(static_cast<int>(static_cast<long>(nc) * k / top),
         static_cast<int>(static_cast<long>(nc) * (k + 1) / top), 0);
  return false;
}

void BeamTyre::keep_ray_window(double phi_rad) {
  cand_.win_len = 0;
  cand_.win_phi_rad = phi_rad;
  if (cand_.elem.empty()) return;
  // Candidates come in increasing column order: the hull is the ring minus its largest
  // gap between consecutive candidate columns (the wrap-around gap included).
  const int nc = p_.n_circ, nl = p_.n_lat;
  const int first = cand_.elem.front() / nl, last = cand_.elem.back() / nl;
  int gap = first + nc - last, after = first;  // the gap and the column that ends it
  int prev = first;
  for (int e : cand_.elem) {
    const int i = e / nl;
    if (i - prev > gap) {
      gap = i - prev;
      after = i;
    }
    prev = i;
  }
  cand_.win_start = after;
  cand_.win_len = nc - gap + 1;
}

// Sectors of the wheel (column ranges) are culled with the ground's broad phase;
// surviving leaves cast one ray per element, all in one batch.
void BeamTyre::find_candidates(const RimPose& pose, const contact::Ground& ground) {
  for (int e : cand_.elem) {
    cand_.of[static_cast<std::size_t>(e)] = -1;
    el_.type_r[static_cast<std::size_t>(e)] = NodeType::free;
  }
  cand_.elem.clear();
  cand_.t_m.clear();
  cand_.normal_W.clear();
  if (soil_) cand_.rays.clear();  // rigid ground keeps it as a buffer
  cand_.ray_e.clear();
  cand_.cols.clear();
  win_.seeds.clear();
  cand_.rays_cast = 0;
  cand_.sectors_tested = 0;

  const int nl = p_.n_lat;
  // On soil an element whose tip is just above the surface can still bear with the lower
  // edge of its tread plane, or on a bulldozed heap: its ray is cast beyond r_ref by an
  // element spacing plus the highest heap, so the candidate set (hence the reaction) does
  // not change abruptly with the pose.
  const double r = soil_reach_m();
  const Eigen::Vector3d x_C = pose.R_WC.col(0), y_C = pose.R_WC.col(1), z_C = pose.R_WC.col(2);
  const double cp = last_.cphi, sp = last_.sphi;
  cand_.fan = {pose.p_W, x_C, y_C, z_C, cp, sp, r};
  constexpr int kLeaf = 4;
  last_.res.ray_window = seed_sectors(pose.phi_rad);
  while (!cand_.sector_stack.empty()) {
    const int whole = cand_.sector_stack.back();
    cand_.sector_stack.pop_back();
    const int b = cand_.sector_stack.back();
    cand_.sector_stack.pop_back();
    const int a = cand_.sector_stack.back();
    cand_.sector_stack.pop_back();
    if (!whole) {
      ++cand_.sectors_tested;
      if (!ground.may_touch(sector_box(a, b, pose.phi_rad))) continue;
      if (b - a > kLeaf) {
        const int m = a + (b - a) / 2;
        cand_.sector_stack.insert(cand_.sector_stack.end(), {m, b, 0, a, m, 0});
        continue;
      }
    }
    if (!soil_) {
      // The rays themselves are made in the ray blocks (flush_rays).
      for (int i = a; i < b; ++i) {
        if (static_cast<long>(cand_.cols.size() + 1) * nl > static_cast<long>(cand_.hits.size()) &&
            !cand_.cols.empty())
          flush_rays(ground);
        cand_.cols.push_back(i);
      }
      continue;
    }
    for (int i = a; i < b; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double c = lay_.cos0[ii] * cp - lay_.sin0[ii] * sp;
      const double s = lay_.sin0[ii] * cp + lay_.cos0[ii] * sp;
      const Eigen::Vector3d dir = c * x_C - s * z_C;
      for (int j = 0; j < nl; ++j) {
        contact::Ray ray;
        ray.origin_W = pose.p_W + lay_.zlat[static_cast<std::size_t>(j)] * y_C;
        ray.dir_W = dir;
        ray.t_max_m = r;
        cand_.rays.push_back(ray);
        cand_.ray_e.push_back(i * nl + j);
        if (cand_.rays.size() == cand_.rays.capacity()) flush_rays(ground);
      }
    }
  }
  flush_rays(ground);
  last_.res.rays = cand_.rays_cast;
  last_.res.sectors = cand_.sectors_tested;
  last_.res.candidates = static_cast<int>(cand_.elem.size());
  keep_ray_window(pose.phi_rad);
}

void BeamTyre::flush_rays(const contact::Ground& ground) {
  const long n = soil_ ? static_cast<long>(cand_.rays.size())
                       : static_cast<long>(cand_.cols.size()) * p_.n_lat;
  if (n == 0) return;
  cand_.rays_cast += static_cast<int>(n);
  if (soil_) {
    flush_soil_rays(ground);
  } else {
    // Blocks of parallel::kRayBlock rays: cast and count the hits per block, the blocks'
    // offsets on the leader, then each block writes its candidates at its offset, in ray
    // order (the serial loop's order and numbers).
    const long blocks = (n + parallel::kRayBlock - 1) / parallel::kRayBlock;
    if (cand_.rays.size() < static_cast<std::size_t>(n))
      cand_.rays.resize(static_cast<std::size_t>(n));
    if (cand_.hits.size() < static_cast<std::size_t>(n))
      cand_.hits.resize(static_cast<std::size_t>(n));
    cand_.block_hits.assign(static_cast<std::size_t>(blocks) + 1, 0);  // last: the end
    bool bad = false;
    parallel::team(parallel::use_team(big(), blocks), parallel::Region::rays,
                   [&](const parallel::Team& t) {
                     for (long b = t.lo(blocks); b < t.hi(blocks); ++b) cast_ray_block(ground, b);
                     t.barrier();
                     if (t.leader()) bad = !place_ray_blocks();
                     t.barrier();
                     if (bad) return;
                     for (long b = t.lo(blocks); b < t.hi(blocks); ++b) add_ray_block(b);
                   });
    cand_.cols.clear();
    if (bad) throw std::runtime_error("beam tyre: ground returned an invalid ray hit distance");
  }
}

void BeamTyre::flush_soil_rays(const contact::Ground& ground) {
  // Blocks of parallel::kRayBlock rays: each block is cast and its candidates' own soil
  // terms set; the leader lists the candidates in ray order (which queues the spans each
  // builds), then the team builds the queued spans in blocks (SoilContact::build_spans).
  const long n = static_cast<long>(cand_.rays.size());
  const long blocks = (n + parallel::kRayBlock - 1) / parallel::kRayBlock;
  const bool par = parallel::use_team(big(), blocks);
  // Serially the batch is cast at once (the ground may split a large batch itself).
  if (!par) ground.cast_rays(cand_.rays.data(), cand_.hits.data(), cand_.rays.size());
  cand_.geom.resize(static_cast<std::size_t>(n));
  cand_.ray_hit.resize(static_cast<std::size_t>(n));
  bool bad = false;
  parallel::team(par, parallel::Region::soil, [&](const parallel::Team& t) {
    for (long b = t.lo(blocks); b < t.hi(blocks); ++b) {
      const long k0 = b * parallel::kRayBlock, k1 = std::min(n, k0 + parallel::kRayBlock);
      if (par)
        ground.cast_rays(cand_.rays.data() + k0, cand_.hits.data() + k0,
                         static_cast<std::size_t>(k1 - k0));
      for (long k = k0; k < k1; ++k)
        cand_.ray_hit[static_cast<std::size_t>(k)] = soil_ray(static_cast<std::size_t>(k));
    }
    t.barrier();
    if (t.leader()) bad = !list_soil_candidates();
    t.barrier();
    if (!bad) soil_->build_spans(t);
  });
  cand_.rays.clear();
  cand_.ray_e.clear();
  if (bad) throw std::runtime_error("beam tyre: ground returned an invalid ray hit distance");
}

bool BeamTyre::list_soil_candidates() {
  // An invalid hit fails the batch before anything is listed (a span queued but never
  // built would pass for built in the step's later evaluations).
  if (std::find(cand_.ray_hit.begin(), cand_.ray_hit.end(), SoilRay::invalid) !=
      cand_.ray_hit.end())
    return false;
  const int nl = p_.n_lat;
  for (std::size_t k = 0; k < cand_.ray_hit.size(); ++k) {
    if (cand_.ray_hit[k] != SoilRay::bears) continue;
    const SoilElementGeom& g = cand_.geom[k];
    const int e = g.element;
    const auto ee = static_cast<std::size_t>(e);
    soil_->list(g);
    cand_.of[ee] = static_cast<int>(cand_.elem.size());
    cand_.elem.push_back(e);
    cand_.t_m.push_back(g.t_hit_m);
    cand_.normal_W.push_back(Eigen::Vector3d::UnitZ());
    el_.type_r[ee] = NodeType::soil;
    el_.bound[ee] = g.t_hit_m - p_.r_ref_m;
    win_.seeds.push_back(e / nl);
  }
  return true;
}

void BeamTyre::cast_ray_block(const contact::Ground& ground, long b) {
  const CandidateSet::Fan& f = cand_.fan;
  const double r = f.r_m;  // as find_candidates
  const int nl = p_.n_lat;
  const long n = static_cast<long>(cand_.cols.size()) * nl;
  const long k0 = b * parallel::kRayBlock, k1 = std::min(n, k0 + parallel::kRayBlock);
  // The block's rays: column cols[k / N_l], layer k % N_l (find_candidates' fan); the
  // direction once per column.
  long q = k0;
  int j = static_cast<int>(k0 % nl);
  while (q < k1) {
    const auto ii = static_cast<std::size_t>(cand_.cols[static_cast<std::size_t>(q / nl)]);
    const double c = lay_.cos0[ii] * f.cp - lay_.sin0[ii] * f.sp;
    const double s = lay_.sin0[ii] * f.cp + lay_.cos0[ii] * f.sp;
    const Eigen::Vector3d dir = c * f.x_C - s * f.z_C;
    for (; j < nl && q < k1; ++j, ++q) {
      contact::Ray& ray = cand_.rays[static_cast<std::size_t>(q)];
      ray.origin_W = f.p_W + lay_.zlat[static_cast<std::size_t>(j)] * f.y_C;
      ray.dir_W = dir;
      ray.t_max_m = r;
    }
    j = 0;
  }
  ground.cast_rays(cand_.rays.data() + k0, cand_.hits.data() + k0,
                   static_cast<std::size_t>(k1 - k0));
  int count = 0;
  for (long k = k0; k < k1; ++k) {
    const double t = cand_.hits[static_cast<std::size_t>(k)].t_m;
    if (!(t < r)) continue;
    if (!std::isfinite(t) || t < 0.0) {
      count = -1;  // reported after the team
      break;
    }
    ++count;
  }
  cand_.block_hits[static_cast<std::size_t>(b)] = count;
}

bool BeamTyre::place_ray_blocks() {
  // Exclusive prefix sum of the hits per block, from the candidates already listed.
  std::size_t at = cand_.elem.size();
  for (int& h : cand_.block_hits) {
    if (h < 0) return false;
    const int count = h;
    h = static_cast<int>(at);
    at += static_cast<std::size_t>(count);
  }
  cand_.elem.resize(at);
  cand_.t_m.resize(at);
  cand_.normal_W.resize(at);
  win_.seeds.resize(at);  // on rigid ground one seed per candidate, in the same order
  return true;
}

void BeamTyre::add_ray_block(long b) {
  const double r = soil_reach_m();
  const int nl = p_.n_lat;
  const long n = static_cast<long>(cand_.cols.size()) * nl;
  const long k0 = b * parallel::kRayBlock, k1 = std::min(n, k0 + parallel::kRayBlock);
  auto at = static_cast<std::size_t>(cand_.block_hits[static_cast<std::size_t>(b)]);
  // Ray k is column cols[k / N_l], layer k % N_l: walked without a division per ray.
  long col = k0 / nl;
  int j = static_cast<int>(k0 % nl);
  for (long k = k0; k < k1; ++k) {
    const contact::RayHit& h = cand_.hits[static_cast<std::size_t>(k)];
    if (h.t_m < r) {
      const int i = cand_.cols[static_cast<std::size_t>(col)];
      const int e = i * nl + j;
      const auto ee = static_cast<std::size_t>(e);
      cand_.of[ee] = static_cast<int>(at);
      cand_.elem[at] = e;
      cand_.t_m[at] = h.t_m;
      cand_.normal_W[at] = h.normal_W;
      el_.type_r[ee] = NodeType::obstacle;
      el_.bound[ee] = h.t_m - r;
      win_.seeds[at] = i;
      ++at;
    }
    if (++j == nl) {
      j = 0;
      ++col;
    }
  }
}

SoilRay BeamTyre::soil_ray(std::size_t k) {
  const double r = soil_reach_m();  // as find_candidates
  const int nl = p_.n_lat;
  const contact::RayHit& h = cand_.hits[k];
  if (!(h.t_m < r)) return SoilRay::misses;
  if (!std::isfinite(h.t_m) || h.t_m < 0.0) return SoilRay::invalid;
  const int e = cand_.ray_e[k];
  // On soil the element bears on the vertical columns under it (soil_contact.h).
  SoilElementGeom& g = cand_.geom[k];
  g.element = e;
  g.origin_W = cand_.rays[k].origin_W;
  g.e_r_W = cand_.rays[k].dir_W;
  Eigen::Vector3d er, et, ez;
  frame_W(e, er, et, ez);
  g.e_theta_W = et;
  g.e_lat_W = ez;
  g.edge_neg = e % nl == 0;
  g.edge_pos = e % nl == nl - 1;
  g.has_ref = soil_pose_valid_;  // set by evaluate() from the first pose on
  if (g.has_ref) {
    // The element's frame at the committed pose: the footprint's owners and slope.
    const RimPose& rp = soil_pose_;
    const auto i = static_cast<std::size_t>(e / nl);
    const double cr = std::cos(rp.phi_rad), sr = std::sin(rp.phi_rad);
    const double c = lay_.cos0[i] * cr - lay_.sin0[i] * sr;
    const double s = lay_.sin0[i] * cr + lay_.cos0[i] * sr;
    g.ref_e_r_W = c * rp.R_WC.col(0) - s * rp.R_WC.col(2);
    g.ref_e_theta_W = -s * rp.R_WC.col(0) - c * rp.R_WC.col(2);
    g.ref_e_lat_W = rp.R_WC.col(1);
    g.ref_origin_W = rp.p_W + lay_.zlat[static_cast<std::size_t>(e % nl)] * g.ref_e_lat_W;
  }
  g.t_hit_m = h.t_m;
  // The tread point in contact (the committed tip, or the unloaded tip for an element
  // entering contact): its sinking speed drives the damping, its slip on the soil
  // (the velocity in the tread plane) the Janosi displacement.
  const Eigen::Vector3d arm = g.origin_W - last_.pose.p_W + soil_->tread_point_m(e) * er;
  const Eigen::Vector3d v = last_.pose.v_W + last_.pose.omega_radps * ez.cross(arm);
  g.v_z_mps = v.z();
  g.v_t_mps = (v - v.dot(er) * er).norm();
  return soil_->add_element(g) ? SoilRay::bears : SoilRay::misses;
}

}  // namespace bt::beamtire

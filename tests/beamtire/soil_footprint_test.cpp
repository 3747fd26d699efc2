// The soil contact's spans and reaction (beamtire/soil_contact.h) against the documented
// span rule, evaluated column by column over a wide box, against sums the weights must
// satisfy, and against a freshly built contact: the fast paths (row skipping, tile-box
// lookup, the per-element reaction memo) must not change which columns an element shares
// or what they push.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include "beamtire/soil_contact.h"
#include "terrain/height_grid.h"
#include "terrain/soil_grid.h"
#include "terrain/soil_presets.h"

namespace bt::beamtire {
namespace {

BeamTyreParams wheel() {
  BeamTyreParams p;
  p.n_circ = 360;
  p.n_lat = 3;
  p.r_ref_m = 0.305;
  p.r_rim_m = 0.2;
  p.width_m = 0.2;
  return p;
}

// Undisturbed surface z = 0.05 x + 0.15 y (bilinear nodes reproduce a plane exactly).
double slope_z(double x, double y) {
  return 0.05 * x + 0.15 * y;
}

std::shared_ptr<const terrain::HeightGrid> sloped_surface() {
  const int n = 41;
  std::vector<double> h;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) h.push_back(slope_z(-1.0 + 0.05 * i, -1.0 + 0.05 * j));
  return std::make_shared<terrain::HeightGrid>(n, n, -1.0, -1.0, 0.05, 0.05, h);
}

// Element (i, j) of a cambered rim (camber 8 degrees, centre at height hub_z over the
// origin), ray at angle i * 2 pi / N_c from the bottom.
SoilElementGeom element(const BeamTyreParams& p, int i, int j, double hub_z) {
  const double g = 8.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d el(0.0, std::cos(g), std::sin(g)), v(0.0, -std::sin(g), std::cos(g));
  const double th = 2.0 * std::numbers::pi * i / p.n_circ;
  SoilElementGeom ge;
  ge.element = ((i + p.n_circ) % p.n_circ) * p.n_lat + j;
  ge.e_r_W = -std::cos(th) * v + std::sin(th) * Eigen::Vector3d::UnitX();
  ge.e_theta_W = std::sin(th) * v + std::cos(th) * Eigen::Vector3d::UnitX();
  ge.e_lat_W = el;
  ge.origin_W = Eigen::Vector3d(0.0, 0.0, hub_z) + ((j - 1) * p.h_lat_m()) * el;
  ge.edge_neg = j == 0;
  ge.edge_pos = j == p.n_lat - 1;
  const Eigen::Vector3d& O = ge.origin_W;
  const Eigen::Vector3d& d = ge.e_r_W;
  ge.t_hit_m = (slope_z(O.x(), O.y()) - O.z()) / (d.z() - 0.05 * d.x() - 0.15 * d.y());
  return ge;
}

// The span rule of soil_contact.h, column by column: for every column of a wide box
// under layer j's strip, the element a = (i, j) whose ray and its successor's bracket the
// column's angle seen from the axis, and a's weight (linear in that angle). Returns
// (ix, iy) -> (a's ray index i, w_a, area).
struct RuleShare {
  int i;
  double w_a, area;
};
std::map<std::pair<long, long>, RuleShare> shares_by_rule(const BeamTyreParams& p, int j,
                                                          double hub_z, double cell) {
  const SoilElementGeom g0 = element(p, 0, j, hub_z);  // ray i = 0 and the layer's frame
  const Eigen::Vector3d& O = g0.origin_W;
  const Eigen::Vector3d down = g0.e_r_W, ahead = g0.e_theta_W;  // i = 0: e_r, e_theta
  const double dth = 2.0 * std::numbers::pi / p.n_circ, half_l = 0.5 * p.h_lat_m();
  std::map<std::pair<long, long>, RuleShare> out;
  for (int ix = -120; ix < 120; ++ix) {
    for (int iy = -120; iy < 120; ++iy) {
      const double x = (ix + 0.5) * cell, y = (iy + 0.5) * cell;
      const Eigen::Vector3d d = Eigen::Vector3d(x, y, slope_z(x, y)) - O;
      const double al = d.dot(g0.e_lat_W);
      double w = cell;  // the covered width at a tread edge; inside the centre rule
      if (g0.edge_neg)
        w -= std::max(0.0, -half_l - (al - 0.5 * cell));
      else if (al < -half_l)
        continue;
      if (g0.edge_pos)
        w -= std::max(0.0, al + 0.5 * cell - half_l);
      else if (al >= half_l)
        continue;
      if (!(w > 0.0)) continue;
      const double t = std::atan2(d.dot(ahead), d.dot(down)) / dth;  // in element spacings
      const int i = static_cast<int>(std::floor(t));
      out[{ix, iy}] = {i, 1.0 - (t - i), cell * std::min(w, cell)};
    }
  }
  return out;
}

TEST(SoilFootprint, SpansFollowTheAngleRuleOnACamberedRimOverASlope) {
  // Elements i = -40 .. 40 of every layer are candidates: the spans of a = -41 .. 40
  // hold the columns whose angle lies between the rays of -41 and 41; the outermost
  // spans' weights renormalise onto their one candidate.
  const BeamTyreParams p = wheel();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  terrain::SoilGrid grid(sp, sloped_surface());
  SoilContact sc(p, grid);
  sc.begin(1e-3);
  const double hub_z = 0.28;  // 25 mm below the unloaded radius at the centre
  for (int i = -40; i <= 40; ++i)
    for (int j = 0; j < p.n_lat; ++j) ASSERT_TRUE(sc.add(element(p, i, j, hub_z)));
  sc.prepare();
  std::map<std::pair<long, long>, SoilContact::ColumnShare> got;
  for (const SoilContact::ColumnShare& c : sc.column_shares()) {
    EXPECT_TRUE(got.emplace(std::make_pair(c.ix, c.iy), c).second)
        << "column in two spans: " << c.ix << " " << c.iy;
  }
  std::size_t expected = 0;
  for (int j = 0; j < p.n_lat; ++j) {
    for (const auto& [key, r] : shares_by_rule(p, j, hub_z, sp.cell_m)) {
      if (r.i < -41 || r.i > 40) continue;
      ++expected;
      const auto it = got.find(key);
      ASSERT_NE(it, got.end()) << key.first << " " << key.second << " layer " << j;
      const SoilContact::ColumnShare& c = it->second;
      const int a = ((r.i + p.n_circ) % p.n_circ) * p.n_lat + j;
      EXPECT_EQ(c.a, a);
      EXPECT_EQ(c.b, ((r.i + 1 + p.n_circ) % p.n_circ) * p.n_lat + j);
      const double w_a = r.i == -41 ? 0.0 : (r.i == 40 ? 1.0 : r.w_a);
      EXPECT_NEAR(c.w_a, w_a, 1e-9);
      EXPECT_NEAR(c.w_a + c.w_b, 1.0, 1e-12);
      EXPECT_NEAR(c.area_m2, r.area, 1e-15);
    }
  }
  EXPECT_EQ(got.size(), expected);
  EXPECT_GT(expected, 2000u);  // a real patch was tested
}

TEST(SoilFootprint, SharesOfEveryColumnSumToItsAreaAndCoverTheTreadWidth) {
  // Level ground, no camber: the elements' shares W_e A_c add up, column by column, to
  // the column's area, and in all to the tread width times the patch length between the
  // outermost spans' rays (less than a cell row at each end).
  const BeamTyreParams p = wheel();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  terrain::SoilGrid grid(sp, 0.0);
  SoilContact sc(p, grid);
  sc.begin(1e-3);
  const double hub_z = 0.29, dth = 2.0 * std::numbers::pi / p.n_circ;
  const int n = 30;
  for (int i = -n; i <= n; ++i) {
    for (int j = 0; j < p.n_lat; ++j) {
      SoilElementGeom g = element(p, i, j, hub_z);
      const double th = dth * i;
      g.e_lat_W = Eigen::Vector3d::UnitY();
      g.origin_W = Eigen::Vector3d(0.0, (j - 1) * p.h_lat_m(), hub_z);
      g.e_r_W = Eigen::Vector3d(std::sin(th), 0.0, -std::cos(th));
      g.e_theta_W = Eigen::Vector3d(std::cos(th), 0.0, std::sin(th));
      g.t_hit_m = hub_z / std::cos(th);
      ASSERT_TRUE(sc.add(g));
    }
  }
  std::vector<double> share(static_cast<std::size_t>(p.element_count()), 0.0);
  double total = 0.0;
  for (const SoilContact::ColumnShare& c : sc.column_shares()) {
    EXPECT_NEAR(c.w_a + c.w_b, 1.0, 1e-12);
    share[static_cast<std::size_t>(c.a)] += c.w_a * c.area_m2;
    share[static_cast<std::size_t>(c.b)] += c.w_b * c.area_m2;
    total += c.area_m2;
  }
  double by_element = 0.0;
  for (double s : share) by_element += s;
  EXPECT_NEAR(by_element, total, 1e-12 * total);
  const double length = hub_z * (std::tan(dth * (n + 1)) - std::tan(-dth * (n + 1)));
  EXPECT_NEAR(total, p.width_m * length, 2.0 * sp.cell_m * p.width_m);
  // An inner element's share: the tread width of its layer times the length between
  // its two neighbours' rays, halved (the weights are tents of one spacing each side).
  const double inner = share[static_cast<std::size_t>(1)];  // i = 0, j = 1
  const double tent = 0.5 * p.h_lat_m() * hub_z * (std::tan(dth) - std::tan(-dth));
  EXPECT_NEAR(inner, tent, 0.5 * sp.cell_m * p.h_lat_m());
}

TEST(SoilFootprint, ReactionMemoFollowsANewPlaneAndACommit) {
  const BeamTyreParams p = wheel();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  sp.damping_Pa_s_per_m = 0.0;
  terrain::SoilGrid grid(sp, 0.0), fresh_grid(sp, 0.0);
  SoilContact sc(p, grid);
  auto geom = [&](double hub_z) {
    SoilElementGeom g = element(p, 0, 1, hub_z);
    g.e_r_W = -Eigen::Vector3d::UnitZ();  // no camber, level ground
    g.e_theta_W = Eigen::Vector3d::UnitX();
    g.e_lat_W = Eigen::Vector3d::UnitY();
    g.origin_W = Eigen::Vector3d(0.0, 0.0, hub_z);
    g.t_hit_m = hub_z;
    return g;
  };
  // The reaction of a contact that saw only this plane.
  auto reference = [&](double hub_z, double u) {
    SoilContact f(p, fresh_grid);
    f.begin(1e-3);
    EXPECT_TRUE(f.add(geom(hub_z)));
    double dg = 0.0;
    const double g = f.reaction(geom(hub_z).element, u, dg);
    return std::make_pair(g, dg);
  };
  const int e = geom(0.3).element;
  const double u = -0.002;
  sc.begin(1e-3);
  ASSERT_TRUE(sc.add(geom(0.295)));
  double dg1 = 0.0, dg2 = 0.0;
  const double g1 = sc.reaction(e, u, dg1);
  EXPECT_GT(g1, 0.0);
  EXPECT_EQ(sc.reaction(e, u, dg2), g1);  // the same u: the same answer
  EXPECT_EQ(dg2, dg1);
  // The next evaluation places the plane 1 mm lower: the same u pushes harder.
  sc.begin(1e-3);
  ASSERT_TRUE(sc.add(geom(0.294)));
  const double g2 = sc.reaction(e, u, dg2);
  EXPECT_GT(g2, g1);
  const auto ref = reference(0.294, u);
  EXPECT_EQ(g2, ref.first);
  EXPECT_EQ(dg2, ref.second);
  // After a commit there the columns have yielded: slightly less deep (2e-5 m, within
  // the elastic rebound p / K_e) they unload along K_e, far stiffer than k s^n.
  const double u_up = u - 2e-5;
  sc.reaction(e, u_up, dg2);  // before the commit: on the yield curve
  const std::vector<int> contact{e};
  std::vector<double> u_r(static_cast<std::size_t>(p.element_count()), 0.0);
  u_r[static_cast<std::size_t>(e)] = u;
  sc.commit(contact, u_r.data(), 0.1);
  sc.begin(1e-3);
  ASSERT_TRUE(sc.add(geom(0.294)));
  double dg3 = 0.0;
  EXPECT_GT(sc.reaction(e, u_up, dg3), 0.0);
  EXPECT_GT(dg3, 10.0 * dg2);
}

// Three uncambered elements of the middle layer on level soil, 1 mm apart in their
// radial displacements.
SoilElementGeom level_element(const BeamTyreParams& p, int i, double hub_z) {
  SoilElementGeom g = element(p, i, 1, hub_z);
  const double th = 2.0 * std::numbers::pi * i / p.n_circ;
  g.e_lat_W = Eigen::Vector3d::UnitY();
  g.origin_W = Eigen::Vector3d(0.0, 0.0, hub_z);
  g.e_r_W = Eigen::Vector3d(std::sin(th), 0.0, -std::cos(th));
  g.e_theta_W = Eigen::Vector3d(std::cos(th), 0.0, std::sin(th));
  g.t_hit_m = hub_z / std::cos(th);
  return g;
}

TEST(SoilFootprint, ReactionFollowsTheNeighboursDisplacementsWithTheSharedColumnsSlope) {
  const BeamTyreParams p = wheel();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.001;
  sp.damping_Pa_s_per_m = 0.0;
  terrain::SoilGrid grid(sp, 0.0), fresh_grid(sp, 0.0);
  const double hub_z = 0.29;
  std::vector<double> u(static_cast<std::size_t>(p.element_count()), 0.0);
  auto setup = [&](SoilContact& sc) {
    sc.begin(1e-3);
    for (int i = -1; i <= 1; ++i) ASSERT_TRUE(sc.add(level_element(p, i, hub_z)));
    sc.bind_displacements(u.data());
    sc.prepare();
  };
  const int e = level_element(p, 0, hub_z).element, en = level_element(p, 1, hub_z).element;
  const int ep = level_element(p, -1, hub_z).element;
  u[static_cast<std::size_t>(ep)] = -0.001;
  u[static_cast<std::size_t>(e)] = -0.002;
  u[static_cast<std::size_t>(en)] = -0.003;
  SoilContact sc(p, grid);
  setup(sc);
  double dg = 0.0, dg1 = 0.0;
  const double g1 = sc.reaction(e, u[static_cast<std::size_t>(e)], dg1);
  EXPECT_GT(g1, 0.0);
  // The successor lifts its tip 1 mm more (u < 0 is toward the axis): the shared columns
  // sink less, so e is pushed less; the memo must not return the old value.
  u[static_cast<std::size_t>(en)] = -0.004;
  const double g2 = sc.reaction(e, u[static_cast<std::size_t>(e)], dg);
  EXPECT_LT(g2, g1);
  SoilContact fresh(p, fresh_grid);
  setup(fresh);
  double dgf = 0.0;
  EXPECT_EQ(fresh.reaction(e, u[static_cast<std::size_t>(e)], dgf), g2);
  EXPECT_EQ(dgf, dg);
  // Virtual work: dg_e/du_f = e_r,z dH_f/du D_ef for f = e and its two neighbours, by
  // central differences.
  const SoilContact::ElementState st = sc.state(e, u[static_cast<std::size_t>(e)]);
  EXPECT_GT(st.dN_ds_prev, 0.0);
  EXPECT_GT(st.dN_ds_next, 0.0);
  EXPECT_NEAR(st.dN_ds, st.dN_ds_self + st.dN_ds_prev + st.dN_ds_next, 1e-9 * st.dN_ds);
  const double h = 1e-8;
  const int fs[3] = {e, ep, en};
  const double D[3] = {st.dN_ds_self, st.dN_ds_prev, st.dN_ds_next};
  for (int t = 0; t < 3; ++t) {
    double& uf = u[static_cast<std::size_t>(fs[t])];
    const double u0 = uf;
    uf = u0 + h;
    const double gp = sc.reaction(e, u[static_cast<std::size_t>(e)], dg);
    uf = u0 - h;
    const double gm = sc.reaction(e, u[static_cast<std::size_t>(e)], dg);
    uf = u0;
    const double expected = sc.e_rz(e) * sc.dH_du(fs[t]) * D[t];
    EXPECT_NEAR((gp - gm) / (2.0 * h), expected, 1e-4 * std::abs(expected)) << t;
  }
  sc.reaction(e, u[static_cast<std::size_t>(e)], dg);
  EXPECT_NEAR(dg, sc.e_rz(e) * sc.dH_du(e) * st.dN_ds_self, 1e-12 * dg);
}

TEST(SoilFootprint, CommitAfterTheSolvesLastReactionEqualsAFreshEvaluation) {
  // Two soils driven through the same three steps of five tilted elements; on one the
  // commit follows a reaction at the committed u (the solve's last call: its group
  // pressures are reused), on the other no reaction was asked (every column evaluated).
  const BeamTyreParams p = wheel();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  terrain::SoilGrid with_memo(sp, 0.0), plain(sp, 0.0);
  SoilContact a(p, with_memo), b(p, plain);
  std::vector<double> u_r(static_cast<std::size_t>(p.element_count()), 0.0);
  for (int step = 0; step < 3; ++step) {
    std::vector<int> contact;
    const double hub_z = 0.29 - 0.002 * step;
    a.begin(1e-3);
    b.begin(1e-3);
    for (int i = -2; i <= 2; ++i) {
      for (int j = 0; j < p.n_lat; ++j) {
        SoilElementGeom g = element(p, i + step, j, hub_z);
        g.e_lat_W = Eigen::Vector3d::UnitY();  // no camber on the level plane
        g.origin_W = Eigen::Vector3d(0.0, (j - 1) * p.h_lat_m(), hub_z);
        const double th = 2.0 * std::numbers::pi * (i + step) / p.n_circ;
        g.e_r_W = Eigen::Vector3d(std::sin(th), 0.0, -std::cos(th));
        g.e_theta_W = Eigen::Vector3d(std::cos(th), 0.0, std::sin(th));
        g.t_hit_m = hub_z / std::cos(th);
        ASSERT_TRUE(a.add(g));
        ASSERT_TRUE(b.add(g));
        contact.push_back(g.element);
        u_r[static_cast<std::size_t>(g.element)] = -0.001 * (j + 1) + 0.0003 * i;
        double dg = 0.0;
        a.reaction(g.element, u_r[static_cast<std::size_t>(g.element)], dg);
      }
    }
    a.commit(contact, u_r.data(), 0.1);
    b.commit(contact, u_r.data(), 0.1);
  }
  EXPECT_GT(with_memo.touched_cells(), 100u);
  EXPECT_EQ(with_memo.touched_cells(), plain.touched_cells());
  EXPECT_EQ(with_memo.esri_ascii(0), plain.esri_ascii(0));
}

}  // namespace
}  // namespace bt::beamtire

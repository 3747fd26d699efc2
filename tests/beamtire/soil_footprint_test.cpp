// The soil contact's footprints and reaction (beamtire/soil_contact.h) against the
// documented owner rule, evaluated column by column over a wide box, and against a
// freshly built contact: the fast paths (row skipping, tile-box lookup, the per-element
// reaction memo) must not change which columns an element owns or what they push.
#include <gtest/gtest.h>

#include <cmath>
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

// The owner rule of soil_contact.h, column by column: the columns element ge owns.
int owned_by_rule(const SoilElementGeom& ge, const BeamTyreParams& p, double cell) {
  const Eigen::Vector3d& O = ge.origin_W;
  const Eigen::Vector3d& er = ge.e_r_W;
  Eigen::Vector3d et = ge.e_theta_W - ge.e_theta_W.dot(er) * er;
  et.normalize();
  const double tan_half = std::tan(std::numbers::pi / p.n_circ), half_l = 0.5 * p.h_lat_m();
  int n = 0;
  for (int ix = -120; ix < 120; ++ix) {
    for (int iy = -120; iy < 120; ++iy) {
      const double x = (ix + 0.5) * cell, y = (iy + 0.5) * cell;
      const Eigen::Vector3d d = Eigen::Vector3d(x, y, slope_z(x, y)) - O;
      const double ar = d.dot(er), at = d.dot(et), al = d.dot(ge.e_lat_W);
      if (!(ar > 0.0) || at < -ar * tan_half || at >= ar * tan_half) continue;
      // The covered width at a tread edge; inside the tread the centre rule.
      double w = cell;
      if (ge.edge_neg)
        w -= std::max(0.0, -half_l - (al - 0.5 * cell));
      else if (al < -half_l)
        continue;
      if (ge.edge_pos)
        w -= std::max(0.0, al + 0.5 * cell - half_l);
      else if (al >= half_l)
        continue;
      n += w > 0.0;
    }
  }
  return n;
}

TEST(SoilFootprint, OwnedColumnsFollowTheOwnerRuleOnACamberedRimOverASlope) {
  const BeamTyreParams p = wheel();
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.0025;
  terrain::SoilGrid grid(sp, sloped_surface());
  SoilContact sc(p, grid);
  sc.begin(1e-3);
  const double hub_z = 0.28;  // 25 mm below the unloaded radius at the centre
  int total = 0;
  for (int i = -40; i <= 40; ++i) {
    for (int j = 0; j < p.n_lat; ++j) {
      const SoilElementGeom ge = element(p, i, j, hub_z);
      if (!sc.add(ge)) continue;
      const int rule = owned_by_rule(ge, p, sp.cell_m);
      EXPECT_EQ(sc.columns_owned(ge.element), rule) << i << " " << j;
      total += rule;
    }
  }
  EXPECT_GT(total, 500);  // a real patch was tested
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

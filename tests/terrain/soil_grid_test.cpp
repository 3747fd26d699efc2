// The soil column law, the sparse soil grid, bulldozing and the presets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <utility>
#include <vector>

#include "terrain/grid_io.h"
#include "terrain/soil_bulldozing.h"
#include "terrain/soil_grid.h"
#include "terrain/soil_law.h"
#include "terrain/soil_presets.h"
#include "tests/test_support.h"

namespace bt::terrain {
namespace {

// Bekker k s^n and the elastic line, written out independently of soil_law.h.
double bekker(double k, double n, double s) {
  return k * std::pow(s, n);
}

TEST(SoilColumn, VirginLoadingFollowsBekkerUnloadingHasSlopeKeReloadingRejoins) {
  const double k = 2e6, n = 1.1, ke = 2e8;
  // Loading from virgin soil: exactly the Bekker curve, on the yield branch.
  double sp = 0.0;
  for (double s = 1e-3; s <= 0.05 + 1e-12; s += 1e-3) {
    const ColumnPressure c = column_pressure(s, sp, k, n, ke);
    EXPECT_TRUE(c.plastic) << s;
    EXPECT_NEAR(c.p_Pa, bekker(k, n, s), 1e-9 * bekker(k, n, s));
    EXPECT_NEAR(c.dp_ds, n * bekker(k, n, s) / s, 1e-6 * n * bekker(k, n, s) / s);
    sp = plastic_sinkage_after(s, c.p_Pa, ke);
  }
  const double smax = 0.05, pmax = bekker(k, n, smax);
  EXPECT_NEAR(sp, smax - pmax / ke, 1e-15);
  // Unloading: pressure falls by K_e per metre of rebound, to zero at the plastic level.
  for (double ds : {1e-5, 1e-4, 2e-4}) {
    const ColumnPressure c = column_pressure(smax - ds, sp, k, n, ke);
    EXPECT_FALSE(c.plastic);
    EXPECT_NEAR(c.p_Pa, std::max(0.0, pmax - ke * ds), 1e-6 * pmax);
    EXPECT_DOUBLE_EQ(c.dp_ds, ke);
  }
  EXPECT_EQ(column_pressure(sp - 1e-6, sp, k, n, ke).p_Pa, 0.0);  // the rut stays
  // Reloading runs along the same elastic line and rejoins the virgin curve at s_max.
  const ColumnPressure at = column_pressure(smax, sp, k, n, ke);
  EXPECT_NEAR(at.p_Pa, pmax, 1e-6 * pmax);
  const ColumnPressure beyond = column_pressure(smax + 1e-3, sp, k, n, ke);
  EXPECT_TRUE(beyond.plastic);
  EXPECT_NEAR(beyond.p_Pa, bekker(k, n, smax + 1e-3), 1e-9 * pmax);
}

// The pow-free elastic branch (elastic_limit_m, column_pressure_fast) against the plain
// law and against min(K_e (s - s_p), k s^n) written out, over loading, unloading and
// reloading of columns of several soils (n below, at and above 1; K_e soft and stiff).
TEST(SoilColumn, ElasticFastPathEqualsThePlainLaw) {
  struct Soil {
    double k, n, ke;
  };
  const Soil soils[] = {
      {2e6, 1.1, 2e8}, {8e5, 0.8, 5e7}, {1.5e6, 1.0, 1e8}, {3e6, 1.3, 3e7}, {2e6, 1.1, 1e5}};
  int fast = 0;
  for (const Soil& so : soils) {
    for (const double smax : {1e-4, 3e-3, 0.02, 0.08}) {
      const double pmax = bekker(so.k, so.n, smax);
      const double sp = plastic_sinkage_after(smax, pmax, so.ke);
      // With the largest sinkage as the estimate (as a column stores it), and without.
      const double sel =
          elastic_limit_m(sp, static_cast<double>(static_cast<float>(smax)), so.k, so.n, so.ke);
      const double sel_fp = elastic_limit_m(sp, 0.0, so.k, so.n, so.ke);
      EXPECT_LE(sel_fp, smax * (1.0 + 1e-12));
      // Never above the crossing of the elastic line and the virgin curve (s_max).
      EXPECT_LE(sel, smax * (1.0 + 1e-12)) << so.n << " " << smax;
      if (so.ke >= 1e7 && sp > 0.0) {
        // Stiff soils: the certified range is all of the unloading line but 1e-5 of it.
        EXPECT_GE(sel - sp, (1.0 - 2e-3) * (smax - sp)) << so.n << " " << smax;
        EXPECT_GT(sel_fp, sp) << so.n << " " << smax;
      }
      for (int i = -20; i <= 400; ++i) {
        const double s = sp + (smax - sp) * (i / 200.0);
        const ColumnPressure a = column_pressure(s, sp, so.k, so.n, so.ke);
        for (const double lim : {sel, sel_fp}) {
          const ColumnPressure b = column_pressure_fast(s, sp, lim, so.k, so.n, so.ke);
          EXPECT_EQ(a.p_Pa, b.p_Pa) << s;
          EXPECT_EQ(a.dp_ds, b.dp_ds) << s;
          EXPECT_EQ(a.plastic, b.plastic) << s;
        }
        const ColumnPressure b = column_pressure_fast(s, sp, sel, so.k, so.n, so.ke);
        // A heap (s_p < 0) yields from its own top.
        const double s_yield = sp < 0.0 ? s - sp : s;
        const double plain = s > sp ? std::min(so.ke * (s - sp), bekker(so.k, so.n, s_yield)) : 0.0;
        EXPECT_NEAR(b.p_Pa, plain, 1e-12 * std::max(plain, 1.0)) << s;
        fast += s > sp && s <= sel;
      }
    }
  }
  EXPECT_GT(fast, 1000);  // the fast branch was exercised
  // Virgin soil and heaps have no certified elastic range.
  EXPECT_EQ(elastic_limit_m(0.0, 0.01, 2e6, 1.1, 2e8), 0.0);
  EXPECT_EQ(elastic_limit_m(-0.005, 0.01, 2e6, 1.1, 2e8), -0.005);
  // A wrong estimate (beyond the crossing) is refused and the fixed point used instead.
  const double sp = plastic_sinkage_after(0.02, bekker(2e6, 1.1, 0.02), 2e8);
  const double far = elastic_limit_m(sp, 0.04, 2e6, 1.1, 2e8);
  EXPECT_GT(far, sp);
  EXPECT_LT(far, 0.02);
}

TEST(SoilColumn, JanosiHanamotoSaturatesAtMohrCoulombStrength) {
  const double c = 1e3, tp = std::tan(30.0 * std::numbers::pi / 180.0), K = 0.01, p = 5e4;
  EXPECT_EQ(janosi_shear_Pa(p, 0.0, c, tp, K), 0.0);
  EXPECT_NEAR(janosi_shear_Pa(p, K, c, tp, K), (c + p * tp) * (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_NEAR(janosi_shear_Pa(p, 50 * K, c, tp, K), c + p * tp, 1e-9 * (c + p * tp));
}

TEST(SoilGrid, SparseTilesAndBytesPerTouchedCell) {
  SoilParams p;
  p.cell_m = 0.01;
  SoilGrid g(p, 0.0);
  EXPECT_EQ(g.find(3, -7), nullptr);
  // A 1 km rut 20 columns wide: memory only along it.
  for (long ix = 0; ix < 100000; ++ix)
    for (long iy = -10; iy < 10; ++iy) g.touch(ix, iy).plastic_sinkage_m = 0.01f;
  EXPECT_EQ(g.touched_cells(), 2000000u);
  const double per_cell = static_cast<double>(g.bytes()) / static_cast<double>(g.touched_cells());
  EXPECT_LE(per_cell, 32.0);  // the target
  EXPECT_DOUBLE_EQ(g.plastic_sinkage_m(99999, -10), static_cast<double>(0.01f));
  EXPECT_DOUBLE_EQ(g.plastic_sinkage_m(99999, 10), 0.0);
  EXPECT_DOUBLE_EQ(g.plastic_sinkage_m(-1, 0), 0.0);
}

TEST(SoilGrid, PatchLookupFindsWhatTheIndexFinds) {
  SoilParams p;
  p.cell_m = 0.01;
  SoilGrid g(p, 0.0);
  // Scattered columns on both sides of 0 (tile boundaries at multiples of 8).
  for (long ix = -19; ix <= 21; ix += 3)
    for (long iy = -17; iy <= 9; iy += 5)
      g.touch(ix, iy).plastic_sinkage_m = 1e-3f * static_cast<float>(ix);
  SoilGrid::Patch patch;
  g.fill_patch(patch, -30, -20, 25, 12);
  int hits = 0;
  for (long ix = -30; ix <= 25; ++ix) {
    for (long iy = -20; iy <= 12; ++iy) {
      EXPECT_EQ(patch.find(ix, iy), g.find(ix, iy)) << ix << " " << iy;
      hits += patch.find(ix, iy) != nullptr;
    }
  }
  EXPECT_EQ(hits, 14 * 6);
  g.fill_patch(patch, 3, 4, 3, 4);  // reused storage, one column
  EXPECT_EQ(patch.find(3, 4), nullptr);
}

TEST(SoilGrid, FinalSurfaceIsReadableBackAsAHeightfield) {
  SoilParams p;
  p.cell_m = 0.02;
  SoilGrid g(p, 0.1);
  g.touch(-3, 2).plastic_sinkage_m = 0.03f;
  g.touch(4, 2).plastic_sinkage_m = 0.01f;
  const std::string text = g.esri_ascii(2);
  const auto path = bt::test::scratch_path("bt_soil_final_test.asc");
  std::ofstream(path) << text;
  const HeightGrid h = load_esri_ascii(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(h.nx(), 8 + 4);
  EXPECT_EQ(h.ny(), 1 + 4);
  // Nodes at the column centres: the rut where it was made, the plane elsewhere.
  EXPECT_NEAR(h.height(g.cell_center_x(-3), g.cell_center_y(2)), 0.07, 1e-8);
  EXPECT_NEAR(h.height(g.cell_center_x(4), g.cell_center_y(2)), 0.09, 1e-8);
  EXPECT_NEAR(h.height(g.cell_center_x(0), g.cell_center_y(2)), 0.1, 1e-12);
  EXPECT_NEAR(h.height(g.cell_center_x(0), g.cell_center_y(0)), 0.1, 1e-12);
}

// Bulldozing: a block of contact columns pressed down by a known plastic increment.
struct PressedBlock {
  std::vector<ColumnIndex> contact;
  double displaced_m3 = 0.0;
};
PressedBlock press_block(SoilGrid& g, long nx, long ny, double ds_m) {
  PressedBlock b;
  for (long ix = 0; ix < nx; ++ix) {
    for (long iy = 0; iy < ny; ++iy) {
      SoilCell& c = g.touch(ix, iy);
      const float before = c.plastic_sinkage_m;
      c.plastic_sinkage_m = static_cast<float>(before + ds_m);
      b.displaced_m3 +=
          (static_cast<double>(c.plastic_sinkage_m) - before) * g.cell_m() * g.cell_m();
      b.contact.emplace_back(ix, iy);
    }
  }
  return b;
}

// Sum of s_p cell^2 over a window (the volume below the undisturbed surface, heaps
// counting negative), and the rut and berm volumes apart.
struct Volumes {
  double net_m3 = 0.0, rut_m3 = 0.0, berm_m3 = 0.0;
};
Volumes volumes(const SoilGrid& g, long lo, long hi) {
  Volumes v;
  const double a = g.cell_m() * g.cell_m();
  for (long ix = lo; ix <= hi; ++ix) {
    for (long iy = lo; iy <= hi; ++iy) {
      const double sp = g.plastic_sinkage_m(ix, iy);
      v.net_m3 += sp * a;
      (sp > 0.0 ? v.rut_m3 : v.berm_m3) += std::abs(sp) * a;
    }
  }
  return v;
}

TEST(SoilBulldozing, DisplacedVolumeIsSharedEquallyByTheRingTimesTheFlowFactor) {
  for (const double flow : {1.0, 0.4, 0.0}) {
    SoilParams p;
    p.cell_m = 0.01;
    p.bulldozing = true;
    p.bulldozing_flow_factor = flow;
    p.bulldozing_smoothing_passes = 0;  // the ring alone
    SoilGrid g(p, 0.0);
    // A rut column left behind the block (s_p > 0): soil is not pushed back into it.
    g.touch(-1, 0).plastic_sinkage_m = 0.002f;
    const PressedBlock b = press_block(g, 5, 3, 0.004);
    SoilBulldozer dozer;
    ASSERT_EQ(dozer.ring(b.contact).size(), 2u * 5u + 2u * 3u);  // the edge neighbours
    dozer.apply(g, b.contact, {}, b.displaced_m3);
    EXPECT_EQ(g.plastic_sinkage_m(-1, 0), static_cast<double>(0.002f));
    // Each of the other 15 ring columns rises by flow * 15 * 4 mm / 15; corners stay.
    const double rise = flow * 15.0 * 0.004 / 15.0;
    EXPECT_NEAR(g.plastic_sinkage_m(-1, 1), -rise, 1e-9);
    EXPECT_NEAR(g.plastic_sinkage_m(5, 0), -rise, 1e-9);
    EXPECT_NEAR(g.plastic_sinkage_m(2, 3), -rise, 1e-9);
    EXPECT_NEAR(g.plastic_sinkage_m(2, -1), -rise, 1e-9);
    EXPECT_EQ(g.plastic_sinkage_m(-1, -1), 0.0);
    EXPECT_NEAR(g.plastic_sinkage_m(2, 1), 0.004, 1e-9);  // the contact keeps its rut
    const Volumes v = volumes(g, -5, 10);
    const double rut_before = 0.002 * 1e-4;  // the old rut column's volume
    EXPECT_NEAR(v.berm_m3, flow * (v.rut_m3 - rut_before), 1e-6 * v.rut_m3);
  }
}

TEST(SoilBulldozing, ErosionLeavesNoSlopeAboveTheAngleAndConservesVolume) {
  SoilParams p;
  p.cell_m = 0.01;
  p.bulldozing = true;
  p.bulldozing_smoothing_passes = 0;
  SoilGrid g(p, 0.0);
  // A deep rut: the ring gets a 50 mm wall, far steeper than 40 degrees (8.4 mm a cell).
  const PressedBlock b = press_block(g, 10, 6, 0.03);
  SoilBulldozer dozer;
  dozer.apply(g, b.contact, {}, b.displaced_m3);
  const Volumes before = volumes(g, -40, 50);
  const double wall = -g.plastic_sinkage_m(-1, 2);
  ASSERT_GT(wall, 0.04);
  const double tan_angle = std::tan(40.0 * std::numbers::pi / 180.0);
  dozer.erode(g, b.contact, dozer.ring(b.contact), 100, tan_angle);
  const Volumes after = volumes(g, -40, 50);
  // Every move is between two columns: the volume is conserved to float rounding.
  EXPECT_NEAR(after.net_m3, before.net_m3, 1e-7 * before.rut_m3);
  EXPECT_NEAR(after.rut_m3, before.rut_m3, 1e-7 * before.rut_m3);  // the contact is not eroded
  // No step between non-contact edge neighbours above tan(angle) cell.
  auto in_contact = [](long ix, long iy) { return ix >= 0 && ix < 10 && iy >= 0 && iy < 6; };
  double steepest = 0.0;
  for (long ix = -40; ix < 50; ++ix) {
    for (long iy = -40; iy < 50; ++iy) {
      if (in_contact(ix, iy)) continue;
      for (const auto& [jx, jy] : {std::pair{ix + 1, iy}, std::pair{ix, iy + 1}}) {
        if (in_contact(jx, jy)) continue;
        const double dh = g.plastic_sinkage_m(ix, iy) - g.plastic_sinkage_m(jx, jy);
        steepest = std::max(steepest, std::abs(dh) / p.cell_m);
      }
    }
  }
  EXPECT_LE(steepest, tan_angle * (1.0 + 1e-3));
  EXPECT_LT(-g.plastic_sinkage_m(-1, 2), 0.5 * wall);  // the wall has slumped
  EXPECT_LT(g.plastic_sinkage_m(-3, 2), 0.0);          // onto the columns beyond the ring
}

TEST(SoilBulldozing, ColumnsTheTreadReleasesAreErodedInto) {
  SoilParams p;
  p.cell_m = 0.01;
  p.bulldozing = true;
  p.bulldozing_smoothing_passes = 50;
  SoilGrid g(p, 0.0);
  // A rut column the tread has just left, beside a 30 mm heap: nothing is displaced.
  g.touch(0, 0).plastic_sinkage_m = 0.03f;
  g.touch(1, 0).plastic_sinkage_m = -0.03f;
  SoilBulldozer dozer;
  dozer.apply(g, {}, {}, 0.0);  // no seeds: nothing moves
  EXPECT_EQ(g.plastic_sinkage_m(1, 0), static_cast<double>(-0.03f));
  const Volumes before = volumes(g, -20, 20);
  dozer.apply(g, {}, {{0, 0}}, 0.0);
  const Volumes after = volumes(g, -20, 20);
  const double tan_angle = std::tan(40.0 * std::numbers::pi / 180.0);
  EXPECT_LE(std::abs(g.plastic_sinkage_m(1, 0) - g.plastic_sinkage_m(0, 0)),
            tan_angle * p.cell_m * (1.0 + 1e-3));
  EXPECT_NEAR(after.net_m3, before.net_m3, 1e-7 * before.rut_m3);
  EXPECT_GE(g.max_heap_m(), -g.plastic_sinkage_m(1, 0));  // the rays' reach covers it
}

TEST(SoilBulldozing, HeapLoadsLikeVirginSoilFromItsOwnTop) {
  // A heap 5 mm high (s_p = -5 mm): the yield pressure takes the sinkage below its top.
  const double k = 2e6, n = 1.1, ke = 2e8, sp = -0.005;
  for (const double s : {-0.004, 0.0, 0.01}) {
    const ColumnPressure c = column_pressure(s, sp, k, n, ke);
    EXPECT_TRUE(c.plastic);
    EXPECT_NEAR(c.p_Pa, bekker(k, n, s - sp), 1e-9 * c.p_Pa);
  }
  EXPECT_EQ(column_pressure(-0.006, sp, k, n, ke).p_Pa, 0.0);  // above the heap's top
  // At the undisturbed level the two forms meet: continuous in s_p through 0.
  EXPECT_NEAR(column_pressure(0.02, -1e-12, k, n, ke).p_Pa, bekker(k, n, 0.02),
              1e-9 * bekker(k, n, 0.02));
}

TEST(SoilPresets, WongTableConvertedToSI) {
  const auto s = find_soil_preset("lete_sand");
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->n, 0.79);
  EXPECT_DOUBLE_EQ(s->k_c, 102e3);
  EXPECT_DOUBLE_EQ(s->k_phi, 5301e3);
  EXPECT_DOUBLE_EQ(s->cohesion_Pa, 1.3e3);
  EXPECT_DOUBLE_EQ(s->friction_angle_deg, 31.1);
  const auto c = find_soil_preset("chrono_soft");
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->k_phi, 0.2e6);
  EXPECT_DOUBLE_EQ(c->elastic_k_Pa_per_m, 4e7);
  EXPECT_FALSE(find_soil_preset("no_such_soil"));
  for (const SoilPreset& sp : soil_presets()) EXPECT_NO_THROW(validate(sp.params)) << sp.name;
}

}  // namespace
}  // namespace bt::terrain

// The soil column law, the sparse soil grid and the presets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "terrain/grid_io.h"
#include "terrain/soil_grid.h"
#include "terrain/soil_law.h"
#include "terrain/soil_presets.h"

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

TEST(SoilGrid, FinalSurfaceIsReadableBackAsAHeightfield) {
  SoilParams p;
  p.cell_m = 0.02;
  SoilGrid g(p, 0.1);
  g.touch(-3, 2).plastic_sinkage_m = 0.03f;
  g.touch(4, 2).plastic_sinkage_m = 0.01f;
  const std::string text = g.esri_ascii(2);
  const auto path = std::filesystem::temp_directory_path() / "bt_soil_final_test.asc";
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

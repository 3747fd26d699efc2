// GeoTIFF terrain through the program: a [ground] heightfield and a [soil] surface given
// as a GeoTIFF (written here with GDAL itself, in UTM) run exactly as the same grid given
// as ESRI ASCII, and soil_final.tif read back with GDAL holds soil_final.asc's surface.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "terrain/grid_io.h"
#include "tests/gdal_test_support.h"
#include "tests/test_support.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

constexpr double kEast = 500000.0, kNorth = 5300000.0;  // UTM 33N corner of the rasters

// A grid of cells whose lower-left corner is at (x_ll, y_ll), written both ways.
struct Terrain {
  int ncols, nrows;
  double x_ll_m, y_ll_m, cell_m;
  std::vector<double> north_first;
};

Terrain undulating(int ncols, int nrows, double x_ll, double y_ll, double cell, double amp) {
  Terrain t{ncols, nrows, x_ll, y_ll, cell, {}};
  for (int r = 0; r < nrows; ++r) {
    const double y = y_ll + (nrows - r - 0.5) * cell;
    for (int c = 0; c < ncols; ++c) {
      const double x = x_ll + (c + 0.5) * cell;
      t.north_first.push_back(amp * std::sin(2.0 * M_PI * x / 0.7) * std::cos(1.3 * y) + 0.002 * x);
    }
  }
  return t;
}

void write_asc(const fs::path& p, const Terrain& t) {
  std::ofstream f(p);
  f << std::setprecision(17) << "ncols " << t.ncols << "\nnrows " << t.nrows << "\nxllcorner "
    << t.x_ll_m << "\nyllcorner " << t.y_ll_m << "\ncellsize " << t.cell_m
    << "\nNODATA_value -9999\n";
  for (int r = 0; r < t.nrows; ++r) {
    for (int c = 0; c < t.ncols; ++c) {
      f << (c ? " " : "") << t.north_first[static_cast<std::size_t>(r * t.ncols + c)];
    }
    f << "\n";
  }
}

// The same cells in UTM 33N, north-up, lower-left corner at (kEast, kNorth).
void write_tif(const fs::path& p, const Terrain& t, int epsg = 32633) {
  test::TiffSpec s;
  s.ncols = t.ncols;
  s.nrows = t.nrows;
  s.values = t.north_first;
  s.geotransform = {{kEast, t.cell_m, 0.0, kNorth + t.nrows * t.cell_m, 0.0, -t.cell_m}};
  s.epsg = epsg;
  s.nodata = -9999.0;
  s.unit = "metre";
  test::write_tiff(p.string(), s);
}

std::string example_text(const std::string& name) {
  return test::slurp(test::source_path("examples/" + name));
}

class GeoTiffScenario : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::temp_dir("bt_geotiff_", "scenario"); }
  void TearDown() override { fs::remove_all(dir_); }
  // Writes the scenario into the scratch folder and runs it; returns the result.
  test::CliResult run(const std::string& name, const std::string& text,
                      const std::string& extra = "") {
    const fs::path f = dir_ / (name + ".toml");
    std::ofstream(f) << text;
    return test::run_beamtire("run " + f.string() + " --out " + (dir_ / name).string() + extra,
                              dir_);
  }
  fs::path dir_;
};

TEST_F(GeoTiffScenario, HeightfieldGeoTiffRunsAsTheSameAsciiGrid) {
  const Terrain t = undulating(60, 20, -0.5, -0.5, 0.05, 0.01);
  write_asc(dir_ / "track.asc", t);
  write_tif(dir_ / "track.tif", t);
  const std::string base =
      example_text("spring_pull.toml") + "\n[ground]\ntype = \"heightfield\"\n";
  const std::string dur = " --set scenario.duration_s=0.5";
  const test::CliResult a = run("asc", base + "file = \"track.asc\"\n", dur);
  ASSERT_EQ(a.status, 0) << a.err;
  const test::CliResult g =
      run("tif", base + "file = \"track.tif\"\norigin_m = [-0.5, -0.5]\n", dur);
  ASSERT_EQ(g.status, 0) << g.err;
  const std::string hub_asc = test::slurp(dir_ / "asc" / "hub.csv");
  EXPECT_GT(hub_asc.size(), 1000u);
  EXPECT_EQ(test::slurp(dir_ / "tif" / "hub.csv"), hub_asc);
  // origin_m moves the road: half a wavelength further west, the undulations flip.
  const test::CliResult z =
      run("tif0", base + "file = \"track.tif\"\norigin_m = [-0.85, -0.5]\n", dur);
  ASSERT_EQ(z.status, 0) << z.err;
  EXPECT_NE(test::slurp(dir_ / "tif0" / "hub.csv"), hub_asc);
}

TEST_F(GeoTiffScenario, SoilSurfaceGeoTiffRunsAsTheSameAsciiGridAndWritesSoilFinalTif) {
  const Terrain t = undulating(20, 20, -0.4, -0.4, 0.04, 0.003);
  write_asc(dir_ / "soil.asc", t);
  write_tif(dir_ / "soil.tif", t);
  const std::string base = example_text("soil_drop.toml");
  const std::string dur = " --set scenario.duration_s=0.3";
  const test::CliResult a =
      run("asc", base, dur + " --set soil.surface=\\\"" + (dir_ / "soil.asc").string() + "\\\"");
  ASSERT_EQ(a.status, 0) << a.err;
  const test::CliResult g = run("tif", base,
                                dur + " --set soil.surface=\\\"" + (dir_ / "soil.tif").string() +
                                    "\\\" --set 'soil.origin_m=[-0.4,-0.4]'");
  ASSERT_EQ(g.status, 0) << g.err;
  const std::string final_asc = test::slurp(dir_ / "tif" / "soil_final.asc");
  EXPECT_EQ(final_asc, test::slurp(dir_ / "asc" / "soil_final.asc"));
  EXPECT_EQ(test::slurp(dir_ / "tif" / "hub.csv"), test::slurp(dir_ / "asc" / "hub.csv"));

  // soil_final.tif, read with GDAL, holds soil_final.asc's cells: in UTM where the
  // surface was a UTM GeoTIFF, in world metres where it was an ESRI grid.
  const terrain::HeightGrid asc =
      terrain::load_esri_ascii((dir_ / "tif" / "soil_final.asc").string());
  const double x_ll = asc.x0_m() - 0.5 * asc.dx_m(), y_ll = asc.y0_m() - 0.5 * asc.dy_m();
  const double y_top = y_ll + asc.ny() * asc.dy_m();
  for (const char* run_name : {"tif", "asc"}) {
    SCOPED_TRACE(run_name);
    const test::TiffRead r = test::read_tiff((dir_ / run_name / "soil_final.tif").string());
    ASSERT_EQ(r.ncols, asc.nx());
    ASSERT_EQ(r.nrows, asc.ny());
    for (int line = 0; line < r.nrows; ++line) {
      for (int px = 0; px < r.ncols; ++px) {
        EXPECT_EQ(r.values[static_cast<std::size_t>(line * r.ncols + px)],
                  asc.node(px, asc.ny() - 1 - line));
      }
    }
    const bool utm = std::string(run_name) == "tif";
    EXPECT_EQ(r.epsg, utm ? 32633 : 0);
    EXPECT_NEAR(r.geotransform[0], utm ? kEast + (x_ll + 0.4) : x_ll, 1e-9);
    EXPECT_NEAR(r.geotransform[3], utm ? kNorth + (y_top + 0.4) : y_top, 1e-9);
    EXPECT_EQ(r.geotransform[1], 0.02);
    EXPECT_EQ(r.geotransform[5], -0.02);
    EXPECT_NE(test::slurp(dir_ / run_name / "run.json").find("soil_final.tif"), std::string::npos);
  }
  EXPECT_LT(asc.min_height_m(), -0.02);  // the dent is in it
}

TEST_F(GeoTiffScenario, BadRastersAndKeysExitWithTwoNamingKeyFileAndReason) {
  const Terrain t = undulating(20, 20, -0.4, -0.4, 0.04, 0.003);
  test::TiffSpec wgs;
  wgs.ncols = t.ncols;
  wgs.nrows = t.nrows;
  wgs.values = t.north_first;
  wgs.geotransform = {{13.0, 1e-6, 0.0, 47.0, 0.0, -1e-6}};
  wgs.epsg = 4326;
  test::write_tiff((dir_ / "wgs.tif").string(), wgs);
  write_asc(dir_ / "soil.asc", t);
  const std::string hf = example_text("spring_pull.toml") + "\n[ground]\ntype = \"heightfield\"\n";
  const std::string soil = example_text("soil_drop.toml");
  const std::string wgs_surface = " --set soil.surface=\\\"" + (dir_ / "wgs.tif").string() + "\\\"";
  const std::string asc_surface =
      " --set soil.surface=\\\"" + (dir_ / "soil.asc").string() + "\\\"";
  struct Case {
    std::string name, text, extra, want1, want2;
  };
  const std::vector<Case> cases = {
      {"geo_ground", hf + "file = \"wgs.tif\"\n", "", "ground.file", "wgs.tif: the raster's CRS"},
      {"geo_soil", soil, wgs_surface, "soil.surface", "geographic (degrees)"},
      {"asc_origin", hf + "file = \"soil.asc\"\norigin_m = [1, 2]\n", "", "ground.origin_m",
       "xllcorner"},
      {"asc_band", hf + "file = \"soil.asc\"\nband = 2\n", "", "ground.band", "GDAL"},
      {"tif_cell", hf + "file = \"wgs.tif\"\ncell_size_m = 0.1\n", "", "ground.cell_size_m",
       "cell size from its file"},
      {"missing", hf + "file = \"missing.tif\"\n", "", "ground.file", "cannot open as a raster"},
      {"soil_asc_origin", soil, asc_surface + " --set 'soil.origin_m=[1,2]'", "soil.origin_m",
       "placed by its header"},
      {"soil_plane_band", soil, " --set soil.band=2", "soil.band", "not to a plane"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const test::CliResult r = run(c.name, c.text, c.extra);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.want1), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.want2), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace bt::engine

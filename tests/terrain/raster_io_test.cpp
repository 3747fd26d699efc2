// Rasters through GDAL (terrain/raster_io.h) against the project's ESRI ASCII reader: the
// tests write a GeoTIFF with GDAL itself and the same grid as ESRI ASCII text, and both
// must give the same nodes at the same world coordinates. Refusals name file and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "terrain/grid_io.h"
#include "terrain/raster_io.h"
#include "tests/gdal_test_support.h"
#include "tests/test_support.h"

namespace bt::terrain {
namespace {

namespace fs = std::filesystem;
using test::TiffSpec;

constexpr int kCols = 5, kRows = 4;
constexpr double kPixel_m = 2.0;
constexpr double kEast = 500000.0, kNorth = 5300000.0;  // UTM 33N lower-left corner

// Distinct heights, row r = 0 northmost (as ESRI and north-up GeoTIFFs list them).
std::vector<double> heights_north_first() {
  std::vector<double> v;
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) v.push_back(0.1 * c + 0.01 * r * r + 0.003 * c * r - 0.25);
  }
  return v;
}

// North-up UTM GeoTIFF of those heights, with a no-data value no cell uses.
TiffSpec utm_spec() {
  TiffSpec s;
  s.ncols = kCols;
  s.nrows = kRows;
  s.values = heights_north_first();
  s.geotransform = {{kEast, kPixel_m, 0.0, kNorth + kRows * kPixel_m, 0.0, -kPixel_m}};
  s.epsg = 32633;
  s.nodata = -9999.0;
  return s;
}

std::string ascii_text(double xllcorner, double yllcorner) {
  std::ostringstream s;
  s << std::setprecision(17) << "ncols " << kCols << "\nnrows " << kRows << "\nxllcorner "
    << xllcorner << "\nyllcorner " << yllcorner << "\ncellsize " << kPixel_m
    << "\nNODATA_value -9999\n";
  const std::vector<double> v = heights_north_first();
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c)
      s << (c ? " " : "") << v[static_cast<std::size_t>(r * kCols + c)];
    s << "\n";
  }
  return s.str();
}

class RasterIo : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::temp_dir("bt_raster_", "io"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string tif(const std::string& name, const TiffSpec& s) {
    const std::string p = (dir_ / name).string();
    test::write_tiff(p, s);
    return p;
  }
  std::string error_of(const std::string& path, const RasterOptions& opt = {}) {
    try {
      load_gdal_raster(path, opt);
    } catch (const GridFormatError& e) {
      return e.what();
    }
    return "(accepted)";
  }
  fs::path dir_;
};

void expect_same_grid(const HeightGrid& a, const HeightGrid& b) {
  ASSERT_EQ(a.nx(), b.nx());
  ASSERT_EQ(a.ny(), b.ny());
  EXPECT_DOUBLE_EQ(a.x0_m(), b.x0_m());
  EXPECT_DOUBLE_EQ(a.y0_m(), b.y0_m());
  EXPECT_DOUBLE_EQ(a.dx_m(), b.dx_m());
  EXPECT_DOUBLE_EQ(a.dy_m(), b.dy_m());
  for (int j = 0; j < a.ny(); ++j) {
    for (int i = 0; i < a.nx(); ++i) EXPECT_EQ(a.node(i, j), b.node(i, j)) << i << ", " << j;
  }
}

TEST_F(RasterIo, GeoTiffGivesTheSameGridAsTheAsciiGridAtTheSameWorldCoordinates) {
  const std::string p = tif("utm.tif", utm_spec());
  // Default origin_m: the raster's lower-left corner at the world origin, as an ASCII grid
  // with xllcorner = yllcorner = 0.
  const RasterGrid r = load_gdal_raster(p);
  expect_same_grid(r.grid, parse_esri_ascii(ascii_text(0.0, 0.0), "same.asc"));
  // Cell centres: node (0, 0) is the centre of the south-west pixel, whose value is the
  // first column of the raster's last line.
  EXPECT_DOUBLE_EQ(r.grid.x0_m(), 0.5 * kPixel_m);
  EXPECT_DOUBLE_EQ(r.grid.y0_m(), 0.5 * kPixel_m);
  EXPECT_EQ(r.grid.node(0, 0), heights_north_first()[(kRows - 1) * kCols]);
  EXPECT_EQ(r.grid.node(kCols - 1, kRows - 1), heights_north_first()[kCols - 1]);
  // The georeferencing is kept for outputs.
  EXPECT_EQ(r.georef.corner_x, kEast);
  EXPECT_EQ(r.georef.corner_y, kNorth);
  EXPECT_EQ(r.georef.metres_per_unit, 1.0);
  EXPECT_NE(r.georef.crs_wkt.find("UTM zone 33N"), std::string::npos) << r.georef.crs_wkt;

  // origin_m moves that corner anywhere in the world.
  RasterOptions o;
  o.origin_x_m = 10.0;
  o.origin_y_m = -4.0;
  const RasterGrid moved = load_gdal_raster(p, o);
  expect_same_grid(moved.grid, parse_esri_ascii(ascii_text(10.0, -4.0), "moved.asc"));
  EXPECT_DOUBLE_EQ(moved.georef.crs_x(10.0), kEast);
  EXPECT_DOUBLE_EQ(moved.georef.crs_y(-4.0 + kPixel_m), kNorth + kPixel_m);
}

TEST_F(RasterIo, SouthUpRasterGivesTheSameGridAsNorthUp) {
  TiffSpec s = utm_spec();
  // Lines south first: positive dy, the first line at the southern edge.
  s.geotransform = {{kEast, kPixel_m, 0.0, kNorth, 0.0, kPixel_m}};
  std::vector<double> v = heights_north_first();
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      s.values[static_cast<std::size_t>(r * kCols + c)] =
          v[static_cast<std::size_t>((kRows - 1 - r) * kCols + c)];
    }
  }
  expect_same_grid(load_gdal_raster(tif("south_up.tif", s)).grid,
                   load_gdal_raster(tif("north_up.tif", utm_spec())).grid);
}

TEST_F(RasterIo, NonSquarePixelsKeepTheirSizes) {
  TiffSpec s = utm_spec();
  s.geotransform = {{kEast, 2.0, 0.0, kNorth + kRows * 3.0, 0.0, -3.0}};
  const HeightGrid g = load_gdal_raster(tif("rect.tif", s)).grid;
  EXPECT_EQ(g.dx_m(), 2.0);
  EXPECT_EQ(g.dy_m(), 3.0);
  EXPECT_EQ(g.y0_m(), 1.5);
}

TEST_F(RasterIo, FeetAreScaledToMetres) {
  // Heights in international feet, then a CRS in US survey feet (NAD83 / New York
  // Long Island, EPSG:2263): cell sizes and positions scale with the CRS's unit.
  TiffSpec s = utm_spec();
  s.unit = "ft";
  const HeightGrid ft = load_gdal_raster(tif("ft.tif", s)).grid;
  const HeightGrid m = load_gdal_raster(tif("m.tif", utm_spec())).grid;
  for (int j = 0; j < m.ny(); ++j) {
    for (int i = 0; i < m.nx(); ++i) EXPECT_DOUBLE_EQ(ft.node(i, j), 0.3048 * m.node(i, j));
  }
  TiffSpec us = utm_spec();
  us.epsg = 2263;
  us.unit = "US survey foot";
  const RasterGrid r = load_gdal_raster(tif("ftus.tif", us));
  const double ftus = 1200.0 / 3937.0;
  EXPECT_NEAR(r.georef.metres_per_unit, ftus, 1e-15);
  EXPECT_NEAR(r.grid.dx_m(), kPixel_m * ftus, 1e-12);
  EXPECT_NEAR(r.grid.x0_m(), 0.5 * kPixel_m * ftus, 1e-12);
  EXPECT_NEAR(r.grid.node(2, 1), ftus * m.node(2, 1), 1e-15);
}

TEST_F(RasterIo, ScaleAndOffsetOfTheBandApply) {
  // Integer centimetres above a 100 m datum: h = raw * 0.01 + 100.
  TiffSpec s = utm_spec();
  s.type = GDT_Int16;
  for (double& v : s.values) v = std::round(v * 1000.0);
  s.scale = 0.01;
  s.offset = 100.0;
  const HeightGrid g = load_gdal_raster(tif("int.tif", s)).grid;
  EXPECT_DOUBLE_EQ(g.node(0, kRows - 1), s.values[0] * 0.01 + 100.0);
}

TEST_F(RasterIo, RasterWithoutCrsIsTakenInMetres) {
  TiffSpec s = utm_spec();
  s.epsg = 0;
  const RasterGrid r = load_gdal_raster(tif("local.tif", s));
  EXPECT_TRUE(r.georef.crs_wkt.empty());
  expect_same_grid(r.grid, parse_esri_ascii(ascii_text(0.0, 0.0), "same.asc"));
}

TEST_F(RasterIo, RefusalsNameTheFileAndTheReason) {
  TiffSpec geo = utm_spec();
  geo.epsg = 4326;
  geo.geotransform = {{13.0, 1e-5, 0.0, 47.0, 0.0, -1e-5}};
  std::string p = tif("wgs84.tif", geo);
  std::string e = error_of(p);
  EXPECT_NE(e.find(p + ": "), std::string::npos) << e;
  EXPECT_NE(e.find("geographic (degrees)"), std::string::npos) << e;

  TiffSpec rot = utm_spec();
  rot.geotransform = {{kEast, kPixel_m, 0.1, kNorth, 0.1, -kPixel_m}};
  p = tif("rotated.tif", rot);
  e = error_of(p);
  EXPECT_NE(e.find(p + ": the raster is rotated"), std::string::npos) << e;

  TiffSpec bare = utm_spec();
  bare.geotransform.reset();
  bare.epsg = 0;
  p = tif("bare.tif", bare);
  e = error_of(p);
  EXPECT_NE(e.find(p + ": the raster has no geotransform"), std::string::npos) << e;

  TiffSpec unit = utm_spec();
  unit.unit = "furlong";
  p = tif("furlong.tif", unit);
  e = error_of(p);
  EXPECT_NE(e.find(p + ": unknown vertical unit \"furlong\""), std::string::npos) << e;

  TiffSpec holes = utm_spec();
  holes.values[1] = -9999.0;  // line 0 (north edge), pixel 1
  holes.values[7] = -9999.0;
  p = tif("holes.tif", holes);
  e = error_of(p);
  EXPECT_NE(e.find(p + ": 2 no-data cells (the first at pixel 1, line 0, world x = 3 m, y = 7 m)"),
            std::string::npos)
      << e;

  RasterOptions band2;
  band2.band = 2;
  e = error_of(tif("one_band.tif", utm_spec()), band2);
  EXPECT_NE(e.find("band 2 asked for, the raster has 1 band"), std::string::npos) << e;

  p = (dir_ / "not_a_raster.tif").string();
  std::ofstream(p) << "hello\n";
  e = error_of(p);
  EXPECT_NE(e.find(p + ": cannot open as a raster"), std::string::npos) << e;
  // An ESRI grid under another name is not read by GDAL's ASCII driver.
  p = (dir_ / "grid.txt").string();
  std::ofstream(p) << ascii_text(0.0, 0.0);
  e = error_of(p);
  EXPECT_NE(e.find(p + ": is an ESRI ASCII grid: name it .asc"), std::string::npos) << e;
  e = error_of((dir_ / "missing.tif").string());
  EXPECT_NE(e.find("missing.tif: cannot open as a raster"), std::string::npos) << e;
}

TEST_F(RasterIo, TooManyCellsAreRefusedBeforeReading) {
  // 20000 x 10001 = 200020000 cells, sparse: the file holds no pixel data, so a reader
  // that read first would get zeros, not an error.
  GDALAllRegister();
  const std::string p = (dir_ / "huge.tif").string();
  char** opts = CSLSetNameValue(nullptr, "SPARSE_OK", "TRUE");
  opts = CSLSetNameValue(opts, "TILED", "YES");
  {
    GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
        p.c_str(), 20000, 10001, 1, GDT_Byte, opts));
    double gt[6] = {0.0, 1.0, 0.0, 10001.0, 0.0, -1.0};
    ds->SetGeoTransform(gt);
  }
  CSLDestroy(opts);
  const std::string e = error_of(p);
  EXPECT_NE(e.find("raster of 20000 x 10001 = 200020000 cells is more than the 200000000"),
            std::string::npos)
      << e;
}

TEST(RasterUnits, VerticalUnitNames) {
  EXPECT_EQ(metres_per_vertical_unit(""), 1.0);
  EXPECT_EQ(metres_per_vertical_unit("metre"), 1.0);
  EXPECT_EQ(metres_per_vertical_unit("M"), 1.0);
  EXPECT_EQ(metres_per_vertical_unit("Feet"), 0.3048);
  EXPECT_EQ(metres_per_vertical_unit("foot"), 0.3048);
  EXPECT_EQ(metres_per_vertical_unit("US survey foot"), 1200.0 / 3937.0);
  EXPECT_EQ(metres_per_vertical_unit("cm"), 0.01);
  EXPECT_FALSE(metres_per_vertical_unit("degree"));
}

TEST_F(RasterIo, WrittenGeoTiffReadsBackWithGdalInTheInputsCrs) {
  CellRaster c;
  c.ncols = 3;
  c.nrows = 2;
  c.x_ll_m = 1.0;
  c.y_ll_m = -0.5;
  c.dx_m = c.dy_m = 0.25;
  c.values_north_first = {1, 2, 3, 4, 5, 6};
  // Plain local grid: world metres, no CRS.
  const std::string local = (dir_ / "local_out.tif").string();
  write_geotiff(local, c, nullptr);
  EXPECT_FALSE(fs::exists(local + ".partial"));
  test::TiffRead r = test::read_tiff(local);
  ASSERT_EQ(r.ncols, 3);
  ASSERT_EQ(r.nrows, 2);
  EXPECT_EQ(r.values, c.values_north_first);
  EXPECT_EQ(r.geotransform, (std::array<double, 6>{1.0, 0.25, 0.0, 0.0, 0.0, -0.25}));
  EXPECT_TRUE(r.crs_wkt.empty());
  EXPECT_EQ(r.unit, "m");

  // Over a UTM raster placed at origin_m = [10, 20]: world x = 11 is 1 m east of its corner.
  const RasterGrid in = load_gdal_raster(tif("utm.tif", utm_spec()), {10.0, 20.0, 1});
  const std::string geo = (dir_ / "utm_out.tif").string();
  write_geotiff(geo, c, &in.georef);
  r = test::read_tiff(geo);
  EXPECT_EQ(r.epsg, 32633);
  EXPECT_EQ(r.geotransform,
            (std::array<double, 6>{kEast - 9.0, 0.25, 0.0, kNorth - 20.0, 0.0, -0.25}));
  // And it reads back through the loader at the same world coordinates.
  RasterOptions back;
  back.origin_x_m = 1.0;
  back.origin_y_m = -0.5;
  const HeightGrid g = load_gdal_raster(geo, back).grid;
  EXPECT_DOUBLE_EQ(g.x0_m(), 1.125);
  EXPECT_DOUBLE_EQ(g.y0_m(), -0.375);
  EXPECT_EQ(g.node(0, 0), 4.0);
  EXPECT_EQ(g.node(2, 1), 3.0);

  // A failed write leaves nothing behind.
  const std::string nowhere = (dir_ / "no_dir" / "x.tif").string();
  EXPECT_THROW(write_geotiff(nowhere, c, nullptr), std::runtime_error);
  EXPECT_FALSE(fs::exists(nowhere + ".partial"));
  EXPECT_FALSE(fs::exists(nowhere));
}

TEST(RasterExample, RoughTrackTifIsRoughTrackAsc) {
  // examples/rough_track.tif holds rough_track.asc's heights in UTM 33N; placed with the
  // asc's lower-left corner as origin_m (xllcenter - cellsize/2), it is the same grid.
  const HeightGrid asc = load_esri_ascii(test::source_path("examples/rough_track.asc"));
  RasterOptions o;
  o.origin_x_m = asc.x0_m() - 0.5 * asc.dx_m();
  o.origin_y_m = asc.y0_m() - 0.5 * asc.dy_m();
  const RasterGrid tif = load_gdal_raster(test::source_path("examples/rough_track.tif"), o);
  ASSERT_EQ(tif.grid.nx(), asc.nx());
  ASSERT_EQ(tif.grid.ny(), asc.ny());
  EXPECT_NEAR(tif.grid.x0_m(), asc.x0_m(), 1e-12);
  EXPECT_NEAR(tif.grid.y0_m(), asc.y0_m(), 1e-12);
  EXPECT_EQ(tif.grid.heights_m(), asc.heights_m());
  EXPECT_NE(tif.georef.crs_wkt.find("UTM zone 33N"), std::string::npos);
}

}  // namespace
}  // namespace bt::terrain

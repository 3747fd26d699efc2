// Heightfield file readers: layout conventions and the error paths (file and line).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "terrain/grid_io.h"

namespace bt::terrain {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/bt_terrain_" + name;
  std::ofstream(path) << text;
  return path;
}

// Expects the loader to throw GridFormatError whose message contains every needle.
template <class F>
void expect_error(F&& load, const std::vector<std::string>& needles) {
  try {
    load();
    FAIL() << "no error";
  } catch (const GridFormatError& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

TEST(EsriAscii, ReadsCellCentresWithTheFirstRowNorthmost) {
  const std::string p = write("ok.asc",
                              "ncols 3\nNROWS 2\nxllcorner 10\nyllcorner 20\ncellsize 0.5\n"
                              "NODATA_value -9999\n1 2 3\n4 5 6\n");
  const HeightGrid g = load_esri_ascii(p);
  EXPECT_EQ(g.nx(), 3);
  EXPECT_EQ(g.ny(), 2);
  EXPECT_DOUBLE_EQ(g.x0_m(), 10.25);  // corner + half a cell
  EXPECT_DOUBLE_EQ(g.y0_m(), 20.25);
  EXPECT_DOUBLE_EQ(g.node(0, 0), 4.0);  // last row is southmost (j = 0)
  EXPECT_DOUBLE_EQ(g.node(2, 1), 3.0);
  const HeightGrid c =
      load_esri_ascii(write("c.asc",
                            "ncols 2\nnrows 2\nxllcenter 1\nyllcenter 2\ndx 0.1\ndy 0.2\n"
                            "0 0\n0 1\n"));
  EXPECT_DOUBLE_EQ(c.x0_m(), 1.0);
  EXPECT_DOUBLE_EQ(c.dy_m(), 0.2);
  EXPECT_DOUBLE_EQ(c.node(1, 0), 1.0);
}

TEST(EsriAscii, ErrorsNameFileAndLine) {
  const std::string head = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n";
  const std::string a = write("short.asc", head + "1 2 3\n4 5\n");
  expect_error([&] { load_esri_ascii(a); }, {a + ":7", "2 values"});
  const std::string b = write("word.asc", head + "1 x 3\n4 5 6\n");
  expect_error([&] { load_esri_ascii(b); }, {b + ":6", "'x' is not a number"});
  const std::string c = write("nodata.asc", head + "nodata_value -9999\n1 2 3\n4 -9999 6\n");
  expect_error([&] { load_esri_ascii(c); }, {c + ":8", "NODATA"});
  const std::string d = write("nan.asc", head + "1 nan 3\n4 5 6\n");
  expect_error([&] { load_esri_ascii(d); }, {d + ":6", "NaN"});
  const std::string e = write("rows.asc", head + "1 2 3\n");
  expect_error([&] { load_esri_ascii(e); }, {e, "1 data rows"});
  const std::string f = write("nohead.asc", "ncols 3\nnrows 2\ncellsize 1\n1 2 3\n4 5 6\n");
  expect_error([&] { load_esri_ascii(f); }, {f, "xllcorner"});
  const std::string g = write("zero.asc",
                              "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\n"
                              "cellsize 0\n1 2\n3 4\n");
  expect_error([&] { load_esri_ascii(g); }, {g, "cell size"});
  const std::string h = write("few.asc",
                              "ncols 1\nnrows 3\nxllcorner 0\nyllcorner 0\n"
                              "cellsize 1\n1\n2\n3\n");
  expect_error([&] { load_esri_ascii(h); }, {h, "at least 2 x 2"});
  expect_error([&] { load_esri_ascii("/nonexistent/x.asc"); }, {"cannot open"});
  const std::string big = write("big.asc",
                                "ncols 100000\nnrows 100000\nxllcorner 0\n"
                                "yllcorner 0\ncellsize 1\n1 2\n");
  // 1e10 nodes: beyond what an int node index reaches and any machine's memory.
  expect_error([&] { load_esri_ascii(big); },
               {big + ":1", "ncols × nrows = 100000 × 100000 = 1e10 nodes"});
}

TEST(EsriAscii, GridSizesOutOfRangeSayWhichKeyAndWhy) {
  const std::string tail = "xllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n";
  const std::string a = write("int_max.asc", "nrows 2\nncols 2147483647\n" + tail);
  expect_error([&] { load_esri_ascii(a); },
               {a + ":2", "ncols = 2147483647 is more than the 100000000"});
  const std::string b = write("half.asc", "ncols 2\nnrows 2.5\n" + tail);
  expect_error([&] { load_esri_ascii(b); },
               {b + ":2", "nrows must be a positive whole number of cells, got 2.5"});
  const std::string c = write("neg.asc", "ncols -3\nnrows 2\n" + tail);
  expect_error([&] { load_esri_ascii(c); }, {c + ":1", "ncols", "got -3"});
  // A header that promises far more than the file holds fails on the data it has (no
  // 1.6 GB allocation up front).
  const std::string d = write("promise.asc", "ncols 10000\nnrows 20000\n" + tail);
  expect_error([&] { load_esri_ascii(d); }, {d + ":6", "row has 2 values, ncols = 10000"});
}

TEST(CsvGrid, ReadsRowsAsIncreasingY) {
  const std::string p = write("ok.csv", "# heights in m\n0, 1, 2\n\n3,4,5\n");
  const HeightGrid g = load_csv_grid(p, -1.0, 2.0, 0.1, 0.2);
  EXPECT_EQ(g.nx(), 3);
  EXPECT_EQ(g.ny(), 2);
  EXPECT_DOUBLE_EQ(g.node(2, 0), 2.0);
  EXPECT_DOUBLE_EQ(g.node(0, 1), 3.0);
  EXPECT_DOUBLE_EQ(g.height(-1.0, 2.2), 3.0);
}

TEST(CsvGrid, ErrorsNameFileAndLine) {
  const std::string a = write("ragged.csv", "0,1,2\n3,4\n");
  expect_error([&] { load_csv_grid(a, 0, 0, 1, 1); }, {a + ":2", "2 values"});
  const std::string b = write("nan.csv", "0,1\n#\nNaN,4\n");
  expect_error([&] { load_csv_grid(b, 0, 0, 1, 1); }, {b + ":3", "column 1", "not finite"});
  const std::string c = write("empty.csv", "0,,1\n1,2,3\n");
  expect_error([&] { load_csv_grid(c, 0, 0, 1, 1); }, {c + ":1", "column 2"});
  const std::string d = write("one.csv", "0,1,2\n");
  expect_error([&] { load_csv_grid(d, 0, 0, 1, 1); }, {d, "at least 2 x 2"});
  const std::string e = write("cell.csv", "0,1\n2,3\n");
  expect_error([&] { load_csv_grid(e, 0, 0, 0.0, 1); }, {e, "cell size"});
  const std::string f = write("none.csv", "# nothing\n");
  expect_error([&] { load_csv_grid(f, 0, 0, 1, 1); }, {f, "no data rows"});
}

}  // namespace
}  // namespace bt::terrain

// The memory-budget rule (terrain/memory_budget.h) and the grid readers' use of it: counts
// in 64 bits without wrapping, the message naming the factors, the count and the
// estimate, and the limit's source; ncols x nrows refused from the header alone.
#include "terrain/memory_budget.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>

#include "terrain/grid_io.h"

namespace bt::terrain {
namespace {

std::string message_of(const MemoryBudget& b, const SizeRequest& r) {
  try {
    check_size(b, r);
  } catch (const MemoryBudgetError& e) {
    return e.what();
  }
  return "";
}

TEST(MemoryBudget, PhysicalMemoryIsPagesTimesPageSize) {
  const double expect =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  EXPECT_EQ(static_cast<double>(physical_memory_bytes()), expect);
  EXPECT_EQ(MemoryBudget::physical().limit_bytes, expect);
  EXPECT_EQ(MemoryBudget::physical().source, "physical memory");
  // 0 GiB means "not set": the physical memory.
  EXPECT_EQ(MemoryBudget::gib(0.0, "x").limit_bytes, expect);
  EXPECT_EQ(MemoryBudget::gib(2.0, "--max-memory-gb 2").limit_bytes, 2.0 * 1073741824.0);
  EXPECT_EQ(MemoryBudget::gib(2.0, "s").divided(4).limit_bytes, 0.5 * 1073741824.0);
}

TEST(MemoryBudget, ProductsSaturateInsteadOfWrapping) {
  // 1e8 x 1e5 overflows int (the product a beam tyre once formed) but not 64 bits.
  EXPECT_EQ(saturating_product({{"a", 100000000}, {"b", 100000}}), 10000000000000ULL);
  // 2^32 x 2^32 wraps to 0 in 64 bits; saturated it stays the largest value.
  EXPECT_EQ(saturating_multiply(1ULL << 32, 1ULL << 32), UINT64_MAX);
  std::vector<SizeFactor> ten(10, SizeFactor{"axis", 100});
  EXPECT_EQ(saturating_product(ten), UINT64_MAX);
  EXPECT_EQ(count_text(UINT64_MAX), "more than 1.8e19");
  EXPECT_EQ(count_text(10000000000000ULL), "1e13");
  EXPECT_EQ(count_text(240), "240");
}

TEST(MemoryBudget, UnitsOfTheMessage) {
  EXPECT_EQ(human_bytes(2.4e15), "2.4 PB");
  EXPECT_EQ(human_bytes(512), "512 B");
  EXPECT_EQ(human_bytes(1.5e6), "1.5 MB");
  EXPECT_EQ(human_gib(23.4 * 1073741824.0), "23.4 GiB");
}

TEST(MemoryBudget, RefusalNamesFactorsCountEstimateAndLimit) {
  SizeRequest r;
  r.context = "pull.toml";
  r.factors = {{"tyre.n_circ (--set)", 100000000}, {"tyre.n_lat (pull.toml:50)", 100000}};
  r.unit = "elements";
  r.unit_one = "element";
  r.total_bytes = 240.0 * 1e13;
  const std::string m = message_of(MemoryBudget::gib(23.4, "physical memory"), r);
  EXPECT_EQ(m,
            "pull.toml: tyre.n_circ (--set) × tyre.n_lat (pull.toml:50) = 100000000 × 100000 = "
            "1e13 elements need about 2.4 PB (estimate 240 B per element) — more than the "
            "23.4 GiB limit (physical memory; raise with --max-memory-gb or [scenario] "
            "max_memory_gb)");
  // Within the limit: no error.
  r.total_bytes = 1e9;
  EXPECT_EQ(message_of(MemoryBudget::gib(23.4, "physical memory"), r), "");
  // Within the limit but beyond a hard cap on the count.
  r.max_count = 1000;
  r.max_count_reason = "elements an int indexes";
  EXPECT_NE(message_of(MemoryBudget::gib(23.4, "p"), r)
                .find("= 1e13 elements: more than the 1000 "
                      "elements an int indexes"),
            std::string::npos);
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/bt_budget_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string grid_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const GridFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(MemoryBudget, EsriHeaderRefusedBeforeTheDataIsRead) {
  // The header claims 1e10 nodes; one data row follows. 16 B per node: 160 GB.
  const std::string big = write("big.asc",
                                "ncols 100000\nnrows 100000\nxllcorner 0\n"
                                "yllcorner 0\ncellsize 1\n1 2\n");
  const std::string m = grid_error([&] { load_esri_ascii(big, MemoryBudget::gib(64.0, "t")); });
  EXPECT_NE(m.find(big + ":1: ncols × nrows = 100000 × 100000 = 1e10 nodes need about 160 GB"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("(estimate 16 B per node) — more than the 64 GiB limit (t;"), std::string::npos)
      << m;
  // A small grid is read under the default (physical) limit, and refused under a limit
  // below its 3 x 2 nodes.
  const std::string small = write("small.asc",
                                  "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                                  "1 2 3\n4 5 6\n");
  EXPECT_EQ(load_esri_ascii(small).nx(), 3);
  const std::string s = grid_error([&] { load_esri_ascii(small, MemoryBudget::gib(1e-9, "t")); });
  EXPECT_NE(s.find("ncols × nrows = 3 × 2 = 6 nodes need about"), std::string::npos) << s;
}

TEST(MemoryBudget, CsvGridCheckedFromTheFirstRowAndTheLineCount) {
  // 4 values in the first row, 3 lines (2 rows and the end of the text): at most 12 nodes.
  const std::string text = "1,2,3,4\n5,6,7,8\n";
  EXPECT_EQ(parse_csv_grid(text, "g.csv", 0, 0, 1, 1).nx(), 4);
  const std::string m =
      grid_error([&] { parse_csv_grid(text, "g.csv", 0, 0, 1, 1, MemoryBudget::gib(1e-9, "t")); });
  EXPECT_NE(m.find("g.csv:1: columns of the first row × lines of the file = 4 × 3 = 12 nodes"),
            std::string::npos)
      << m;
}

}  // namespace
}  // namespace bt::terrain

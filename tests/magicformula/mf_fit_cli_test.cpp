// `beamtire mf-fit` end to end: a data file with other column names and units (kN,
// degrees, percent) read through --columns, bad rows skipped and counted in the report,
// the fitted .tir loads and reproduces the generating curves; missing columns and bad
// maps are refused with file, line and the column named.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"

#include "tests/test_support.h"

namespace bt::mf {
namespace {

namespace fs = std::filesystem;

std::string src_dir() {
  return test::source_dir();
}
using test::CliResult;
CliResult run(const std::string& args) {
  return test::run_cli(BT_BEAMTIRE_EXE, args);
}

using test::slurp;

class MfFitCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mf_fit_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    gen = load_tir(src_dir() + "/examples/tir/MagicFormula61_Parameters.tir");
    // Lateral sweeps at three loads, as a test rig logs them: load in kN, slip angle in
    // degrees, slip ratio in percent, side force in kN, aligning moment in N m.
    const MfModel m(gen);
    std::ofstream f(dir / "rig.csv");
    f << "FZ,SA,SR,IA,P,V,FY,MZ\n";
    unsigned seed = 7;
    auto noise = [&]() {  // deterministic +-1 % (uniform)
      seed = seed * 1103515245u + 12345u;
      return 0.02 * (((seed >> 8) & 0xffff) / 65535.0 - 0.5);
    };
    for (double fz : {3000.0, 6000.0, 9000.0}) {
      for (int i = 0; i <= 24; ++i) {
        MfInput in;
        in.Fz_N = fz;
        in.alpha_rad = (-12.0 + i) * std::numbers::pi / 180.0;
        in.Vx_mps = 16.7;
        in.p_Pa = gen.NOMPRES;
        const MfOutput o = m.evaluate_forces(in);
        f << fz / 1000.0 << "," << -12.0 + i << ",0,0," << gen.NOMPRES << ",16.7,"
          << o.Fy_N * (1 + noise()) / 1000.0 << "," << o.Mz_Nm * (1 + noise()) << "\n";
      }
    }
    f << "nan,1,0,0,260000,16.7,1,1\n";     // NaN load
    f << "5000,2,0,0,260000,16.7,,1\n";     // empty cell
    f << "0,3,0,0,260000,16.7,1,1\n";       // no load
    f << "5000,abc,0,0,260000,16.7,1,1\n";  // malformed
    std::ofstream map(dir / "map.toml");
    map << "[columns]\n"
           "Fz_N = { name = \"FZ\", unit = \"kN\" }\n"
           "alpha_rad = { name = \"SA\", unit = \"deg\" }\n"
           "kappa = { name = \"SR\", unit = \"%\" }\n"
           "gamma_rad = { name = \"IA\", unit = \"deg\" }\n"
           "p_Pa = \"P\"\n"
           "Vx_mps = \"V\"\n"
           "Fy_N = { name = \"FY\", unit = \"kN\" }\n"
           "Mz_Nm = \"MZ\"\n";
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
  MfParams gen;
};

TEST_F(MfFitCli, MappedColumnsBadRowsAndReport) {
  const std::string args = (dir / "rig.csv").string() + " --version 61 --start " + src_dir() +
                           "/examples/tir/MagicFormula61_Parameters.tir --out " +
                           (dir / "fit.tir").string() + " --columns " +
                           (dir / "map.toml").string() + " --report " + (dir / "rep").string();
  const CliResult r = run("mf-fit " + args);
  ASSERT_EQ(r.status, 0) << r.err;
  // The empty side-force cell drops that sample only: its row still gives M_z.
  EXPECT_NE(r.err.find("3 skipped: 1 NaN, 1 Fz <= 0, 1 malformed; 1 channel samples dropped"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(dir / "rep" / "fit_rows.csv"),
            "skipped_nan,skipped_fz,skipped_malformed,cells_dropped,rows\n1,1,1,1,76\n");
  // Each is located: line, column (number and the file's header name), reason.
  for (const char* where : {"rig.csv:77:1 (FZ): missing value \"nan\"; row dropped",
                            "rig.csv:78:7 (FY): missing value \"\"; Fy_N sample dropped",
                            "rig.csv:79:1 (FZ): Fz <= 0; row dropped",
                            "rig.csv:80:2 (SA): \"abc\" is not a number; row dropped"}) {
    EXPECT_NE(r.err.find(where), std::string::npos) << where << "\n" << r.err;
  }
  EXPECT_EQ(slurp(dir / "rep" / "fit_skipped.csv"),
            "line,column,name,reason,dropped\n"
            "77,1,FZ,missing value 'nan',row\n"
            "78,7,FY,missing value '',Fy_N\n"
            "79,1,FZ,Fz <= 0,row\n"
            "80,2,SA,'abc' is not a number,row\n");
  const std::string errs = slurp(dir / "rep" / "fit_errors.csv");
  EXPECT_NE(errs.find("Fy_N,3000,25,"), std::string::npos) << errs;
  EXPECT_NE(errs.find("Mz_Nm,9000,25,"), std::string::npos) << errs;
  EXPECT_TRUE(fs::exists(dir / "rep" / "fit_Fy_N.png"));
  EXPECT_FALSE(fs::exists(dir / "fit.tir.partial"));
  // The fitted file loads and gives the generating side force (units converted right).
  const MfParams fit = load_tir((dir / "fit.tir").string());
  EXPECT_EQ(fit.version, MfVersion::mf61);
  const MfModel a(gen), b(fit);
  for (double deg : {-10.0, -3.0, 1.0, 6.0, 11.0}) {
    MfInput in;
    in.Fz_N = 6000.0;
    in.alpha_rad = deg * std::numbers::pi / 180.0;
    in.Vx_mps = 16.7;
    const double ref = a.evaluate_forces(in).Fy_N;
    EXPECT_NEAR(b.evaluate_forces(in).Fy_N, ref, 0.01 * 6000.0) << deg;
  }
  EXPECT_NEAR(fit.ALPMAX, 12.0 * std::numbers::pi / 180.0, 1e-12);  // data range
}

// --strict-rows: the first malformed cell is an error naming file:line:column, and
// nothing is written.
TEST_F(MfFitCli, StrictRowsRefusesAMalformedCell) {
  const CliResult r = run("mf-fit " + (dir / "rig.csv").string() + " --version 61 --out " +
                          (dir / "fit.tir").string() + " --columns " + (dir / "map.toml").string() +
                          " --strict-rows");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rig.csv:80:2: column 'SA' (alpha_rad): \"abc\" is not a number"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "fit.tir"));
  // A line with the wrong number of fields is malformed too.
  {
    std::ofstream f(dir / "ragged.csv");
    f << "Fz_N,kappa,alpha_rad,Fy_N\n4000,0,0.1,-2000\n4000,0\n";
  }
  const CliResult rr = run("mf-fit " + (dir / "ragged.csv").string() + " --version 61 --out " +
                           (dir / "fit.tir").string() + " --strict-rows");
  EXPECT_EQ(rr.status, 2);
  EXPECT_NE(rr.err.find("ragged.csv:3: 2 fields, the header has 4 (--strict-rows)"),
            std::string::npos)
      << rr.err;
}

// Many bad rows: the first 20 on stderr, then how many more and where all of them are.
TEST_F(MfFitCli, SkippedRowsBeyondTwentyAreCountedAndAllReported) {
  {
    std::ifstream in(dir / "rig.csv");
    std::ofstream f(dir / "many.csv");
    f << in.rdbuf();
    for (int k = 0; k < 21; ++k) f << "5000,1,0,0,260000,16.7,x,y\n";  // both channels bad
  }
  const CliResult r =
      run("mf-fit " + (dir / "many.csv").string() +
          " --version 61 --max-iterations 5 --no-plots --out " + (dir / "fit.tir").string() +
          " --columns " + (dir / "map.toml").string() + " --report " + (dir / "rep").string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::size_t listed = 0;
  for (std::size_t p = r.err.find("  skipped "); p != std::string::npos;
       p = r.err.find("  skipped ", p + 1)) {
    ++listed;
  }
  EXPECT_EQ(listed, 20u) << r.err;
  // 4 from rig.csv and 2 cells in each of the 21 rows.
  EXPECT_NE(r.err.find("... 26 more (all in " + (dir / "rep").string() + "/fit_skipped.csv)"),
            std::string::npos)
      << r.err;
  const std::string all = slurp(dir / "rep" / "fit_skipped.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(all.begin(), all.end(), '\n')), 1u + 4 + 42);
  EXPECT_NE(all.find("101,8,MZ,'y' is not a number,row\n"), std::string::npos) << all;
}

TEST_F(MfFitCli, MissingColumnIsRefused) {
  // Without the map the rig's names are not found: refused, naming the column.
  const CliResult r = run("mf-fit " + (dir / "rig.csv").string() + " --version 61 --out " +
                          (dir / "fit.tir").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rig.csv:1: missing column 'Fz_N'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--columns"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "fit.tir"));
}

TEST_F(MfFitCli, NoMeasuredChannelAndBadMapAreRefused) {
  {
    std::ofstream f(dir / "in.csv");
    f << "Fz_N,kappa,alpha_rad\n4000,0,0.1\n";
  }
  CliResult r = run("mf-fit " + (dir / "in.csv").string() + " --version 52 --out " +
                    (dir / "fit.tir").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no measured channel"), std::string::npos) << r.err;
  {
    std::ofstream map(dir / "bad.toml");
    map << "[columns]\nFz_N = \"FZ\"\nalpha_rad = { name = \"SA\", unit = \"grad\" }\n";
  }
  r = run("mf-fit " + (dir / "rig.csv").string() + " --version 61 --out " +
          (dir / "fit.tir").string() + " --columns " + (dir / "bad.toml").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.toml:3: [columns] alpha_rad.unit: unknown unit"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace bt::mf

// `beamtire mf-eval` and `mf-curves` end to end: the program reads the example grid,
// writes every row with the promised columns and the library's values, rejects a bad
// grid with line and column and leaves no partial output; mf-curves sweeps as asked.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"
#include "magicformula/pacejka2006_file.h"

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

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

class MfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mf_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  const std::string tir_ = src_dir() + "/examples/tir/MagicFormula61_Parameters.tir";
};

TEST_F(MfCli, EvaluatesTheExampleGrid) {
  const fs::path out = dir_ / "out.csv";
  const CliResult r = run("mf-eval " + tir_ + " --input " + src_dir() +
                          "/examples/mf_grid.csv --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out);
  ASSERT_EQ(rows.size(), 29u);  // header + 28 points
  ASSERT_EQ(rows[0].size(), 30u);
  EXPECT_EQ(rows[0][0], "Fz_N");
  EXPECT_EQ(rows[0][8], "Fx_N");
  EXPECT_EQ(rows[0][29], "omega_radps_used");
  // Each row equals the library's evaluation of its inputs.
  const MfModel m(load_tir(tir_));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 30u);
    MfInput in;
    in.Fz_N = std::stod(rows[i][0]);
    in.kappa = std::stod(rows[i][1]);
    in.alpha_rad = std::stod(rows[i][2]);
    in.gamma_rad = std::stod(rows[i][3]);
    in.phit_1pm = std::stod(rows[i][4]);
    in.Vx_mps = std::stod(rows[i][5]);
    in.p_Pa = std::stod(rows[i][6]);
    in.omega_radps = std::stod(rows[i][7]);
    const MfOutput o = m.evaluate(in);
    EXPECT_NEAR(std::stod(rows[i][8]), o.Fx_N, 1e-8 * (1 + std::abs(o.Fx_N)));
    EXPECT_NEAR(std::stod(rows[i][9]), o.Fy_N, 1e-8 * (1 + std::abs(o.Fy_N)));
    EXPECT_NEAR(std::stod(rows[i][12]), o.Mz_Nm, 1e-8 * (1 + std::abs(o.Mz_Nm)));
    EXPECT_NEAR(std::stod(rows[i][29]), o.omega_used_radps, 1e-8 * (1 + o.omega_used_radps));
  }
  // Options reach the model: --no-limits changes a row beyond the limits.
  const fs::path out2 = dir_ / "out2.csv";
  const fs::path grid = dir_ / "g.csv";
  std::ofstream(grid) << "Fz_N,kappa,alpha_rad,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n"
                      << "4000,1.5,0,0,0,16,0,0\n";
  ASSERT_EQ(run("mf-eval " + tir_ + " -i " + grid.string() + " -o " + out.string()).status, 0);
  ASSERT_EQ(
      run("mf-eval " + tir_ + " -i " + grid.string() + " -o " + out2.string() + " --no-limits")
          .status,
      0);
  EXPECT_NE(read_csv(out)[1][8], read_csv(out2)[1][8]);
}

TEST_F(MfCli, BadGridNamesLineAndColumnAndWritesNothing) {
  const fs::path grid = dir_ / "bad.csv";
  const fs::path out = dir_ / "out.csv";
  std::ofstream(grid) << "Fz_N,kappa,alpha_rad,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n"
                      << "4000,0,0,0,0,16,0,0\n"
                      << "4000,0.1,x,0,0,16,0,0\n";
  CliResult r = run("mf-eval " + tir_ + " -i " + grid.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv:3:3: column 'alpha_rad': expected a finite number, got 'x'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  std::ofstream(grid) << "Fz_N,kappa,alpha,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n";
  r = run("mf-eval " + tir_ + " -i " + grid.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv:1:3: unknown column 'alpha'"), std::string::npos) << r.err;
  std::ofstream(grid) << "Fz_N,kappa,alpha_rad,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n"
                      << "4000,0,0,0,16,0,0\n";
  r = run("mf-eval " + tir_ + " -i " + grid.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv:2: expected 8 columns, found 7"), std::string::npos) << r.err;
  // A malformed property file: file, line, key.
  const fs::path tir = dir_ / "bad.tir";
  std::ofstream(tir) << "[MODEL]\nFITTYP = 61\n[VERTICAL]\nFNOMIN = four\n";
  r = run("mf-eval " + tir.string() + " -i " + grid.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.tir:4: [VERTICAL] FNOMIN: expected a number, got 'four'"),
            std::string::npos)
      << r.err;
}

TEST_F(MfCli, CurvesSweepTheRequestedSlip) {
  const fs::path out = dir_ / "curves.csv";
  const CliResult r =
      run("mf-curves " + tir_ + " --sweep alpha --fz 3000,6000 --from -0.2 --to 0.2 -n 41 " +
          "--output " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out);
  ASSERT_EQ(rows.size(), 1u + 2 * 41);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][2]), -0.2);
  EXPECT_DOUBLE_EQ(std::stod(rows[41][2]), 0.2);
  EXPECT_DOUBLE_EQ(std::stod(rows[42][0]), 6000.0);
  // Fy falls through zero as alpha rises (ISO-W).
  EXPECT_GT(std::stod(rows[1][9]), 0.0);
  EXPECT_LT(std::stod(rows[41][9]), 0.0);
}

// The thesis's own .tire file goes through the same commands: every row equals the
// library's evaluation of the same loaded parameters (Fx, Fy, Mz), the signs are ISO-W,
// and M_y is the 2006 rolling resistance A.5.63 written out here from the file's values
// (R_0 = 0.313 m, q_sy1 = 0.01, q_sy2 = 0, V_0 = 16.67 m/s, lambda_My = 1), as on the rig.
TEST_F(MfCli, EvaluatesTheThesisTireFile) {
  const std::string tire = src_dir() + "/examples/thesis_205_60R15.tire";
  const fs::path out = dir_ / "tire.csv";
  const CliResult r = run("mf-eval " + tire + " --input " + src_dir() +
                          "/examples/mf_grid.csv --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out);
  ASSERT_EQ(rows.size(), 29u);
  const MfModel m(load_pacejka2006_file(tire).params);
  int drive_rows = 0, brake_rows = 0, slip_angle_rows = 0, rolling_rows = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 30u);
    MfInput in;
    in.Fz_N = std::stod(rows[i][0]);
    in.kappa = std::stod(rows[i][1]);
    in.alpha_rad = std::stod(rows[i][2]);
    in.gamma_rad = std::stod(rows[i][3]);
    in.phit_1pm = std::stod(rows[i][4]);
    in.Vx_mps = std::stod(rows[i][5]);
    in.p_Pa = std::stod(rows[i][6]);
    in.omega_radps = std::stod(rows[i][7]);
    const MfOutput o = m.evaluate(in);
    const double Fx = std::stod(rows[i][8]), Fy = std::stod(rows[i][9]);
    EXPECT_NEAR(Fx, o.Fx_N, 1e-8 * (1 + std::abs(o.Fx_N))) << "row " << i;
    EXPECT_NEAR(Fy, o.Fy_N, 1e-8 * (1 + std::abs(o.Fy_N))) << "row " << i;
    EXPECT_NEAR(std::stod(rows[i][12]), o.Mz_Nm, 1e-8 * (1 + std::abs(o.Mz_Nm))) << "row " << i;
    const double Vr = std::stod(rows[i][13]) * std::stod(rows[i][29]);  // R_e Omega
    const double My = -in.Fz_N * 0.313 * (0.01 * std::atan(Vr / 16.67) + 0.0 * Fx / 4000.0);
    EXPECT_NEAR(std::stod(rows[i][11]), My, 1e-8 * (1 + std::abs(My))) << "row " << i;
    // ISO-W: kappa > 0 drives, alpha > 0 pulls toward -y (pure slip rows).
    const bool straight = in.alpha_rad == 0.0 && in.gamma_rad == 0.0 && in.Vx_mps > 1.0;
    const bool free_rolling = in.kappa == 0.0 && in.gamma_rad == 0.0 && in.phit_1pm == 0.0;
    if (straight && in.kappa > 0.0) {
      EXPECT_GT(Fx, 0.0) << "row " << i;
      ++drive_rows;
    }
    if (straight && in.kappa < 0.0) {
      EXPECT_LT(Fx, 0.0) << "row " << i;
      ++brake_rows;
    }
    if (free_rolling && in.alpha_rad > 0.0) {
      EXPECT_LT(Fy, 0.0) << "row " << i;
      ++slip_angle_rows;
    }
    if (in.Vx_mps > 1.0 && in.kappa == 0.0) {
      EXPECT_LT(std::stod(rows[i][11]), 0.0) << "row " << i << ": M_y opposes rolling";
      ++rolling_rows;
    }
  }
  EXPECT_GE(drive_rows, 6);
  EXPECT_GE(brake_rows, 6);
  EXPECT_GE(slip_angle_rows, 3);
  EXPECT_GE(rolling_rows, 5);
  EXPECT_NE(r.err.find(".tire"), std::string::npos) << r.err;

  // mf-curves reads it too: Fy falls through zero as alpha rises.
  const fs::path curves = dir_ / "tire_curves.csv";
  ASSERT_EQ(run("mf-curves " + tire + " --sweep alpha --fz 4000 --from -0.1 --to 0.1 -n 3 -o " +
                curves.string())
                .status,
            0);
  const auto c = read_csv(curves);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_GT(std::stod(c[1][9]), 0.0);
  EXPECT_NEAR(std::stod(c[2][9]), 0.0, 50.0);  // lambda_Hy = lambda_Vy = 0: no offset
  EXPECT_LT(std::stod(c[3][9]), 0.0);
}

// Several files and pressures into one CSV, as a tyre comparison is made: the rows
// carry the file name and the sweep, and each equals the library's evaluation.
TEST_F(MfCli, CurvesCompareSeveralTyresAndPressures) {
  const fs::path out = dir_ / "compare.csv";
  const std::string t61 = src_dir() + "/examples/tir/MagicFormula61_Parameters.tir";
  const std::string t52 = src_dir() + "/examples/tir/MagicFormula52_Parameters.tir";
  const CliResult r = run("mf-curves " + t61 + " " + t52 +
                          " --sweep alpha,kappa --fz 3000,5000 --pressure 200000,240000 "
                          "--from -0.1 --to 0.1 -n 5 -o " +
                          out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out);
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 2 * 2 * 5);
  ASSERT_EQ(rows[0].size(), 32u);
  EXPECT_EQ(rows[0][30], "tyre");
  EXPECT_EQ(rows[0][31], "sweep");
  const MfModel m61(load_tir(t61)), m52(load_tir(t52));
  int seen61 = 0, seen52 = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& c = rows[i];
    MfInput in;
    in.Fz_N = std::stod(c[0]);
    in.kappa = std::stod(c[1]);
    in.alpha_rad = std::stod(c[2]);
    in.Vx_mps = std::stod(c[5]);
    in.p_Pa = std::stod(c[6]);
    const bool is61 = c[30] == "MagicFormula61_Parameters.tir";
    (is61 ? seen61 : seen52)++;
    EXPECT_EQ(c[31], in.kappa != 0.0 ? "kappa" : (in.alpha_rad != 0.0 ? "alpha" : c[31]));
    const MfOutput o = (is61 ? m61 : m52).evaluate(in);
    EXPECT_NEAR(std::stod(c[9]), o.Fy_N, 1e-6 * (1.0 + std::abs(o.Fy_N))) << i;
    EXPECT_NEAR(std::stod(c[8]), o.Fx_N, 1e-6 * (1.0 + std::abs(o.Fx_N))) << i;
  }
  EXPECT_EQ(seen61, 40);
  EXPECT_EQ(seen52, 40);
  // The 6.1 file has a pressure model: the two pressures give different side forces.
  EXPECT_NE(rows[1][9], rows[1 + 2 * 2 * 5][9]);
  EXPECT_EQ(rows[1][6], "200000");
  EXPECT_EQ(rows[1 + 2 * 2 * 5][6], "240000");
}

// Combined slip in one call: lists of fixed kappa (for the alpha sweep) and alpha (for
// the kappa sweep) give one curve per value, each point equal to the library's
// evaluation at that (kappa, alpha); --out names the file (--output is the same).
TEST_F(MfCli, CurvesTakeListsOfFixedSlips) {
  const fs::path out = dir_ / "combined.csv";
  const CliResult r = run("mf-curves " + tir_ +
                          " --sweep alpha,kappa --kappa -0.1,0,0.1 --alpha 0,0.05 --fz 4000 "
                          "--from -0.2 --to 0.2 -n 9 --out " +
                          out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("5 curves x 9 points"), std::string::npos) << r.err;
  const auto rows = read_csv(out);
  ASSERT_EQ(rows.size(), 1u + (3 + 2) * 9);
  const MfModel m(load_tir(tir_));
  std::map<std::string, std::set<std::string>> fixed;  // sweep -> fixed other slip values
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& c = rows[i];
    const std::string sweep = c[31];
    fixed[sweep].insert(sweep == "alpha" ? c[1] : c[2]);
    // The curve's fixed value is constant over its 9 points.
    const std::size_t first = 1 + (i - 1) / 9 * 9;
    EXPECT_EQ(sweep == "alpha" ? c[1] : c[2], sweep == "alpha" ? rows[first][1] : rows[first][2]);
    MfInput in;
    in.Fz_N = std::stod(c[0]);
    in.kappa = std::stod(c[1]);
    in.alpha_rad = std::stod(c[2]);
    in.Vx_mps = std::stod(c[5]);
    in.p_Pa = std::stod(c[6]);
    const MfOutput o = m.evaluate(in);
    EXPECT_NEAR(std::stod(c[8]), o.Fx_N, 1e-6 * (1.0 + std::abs(o.Fx_N))) << i;
    EXPECT_NEAR(std::stod(c[9]), o.Fy_N, 1e-6 * (1.0 + std::abs(o.Fy_N))) << i;
  }
  EXPECT_EQ(fixed["alpha"], (std::set<std::string>{"-0.1", "0", "0.1"}));
  EXPECT_EQ(fixed["kappa"], (std::set<std::string>{"0", "0.05"}));
  // Combined slip: at kappa = 0.1 the side force at alpha = 0.2 is smaller than at
  // kappa = 0 (the friction ellipse), so the curves really differ.
  auto fy_at = [&](const std::string& kappa) {
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i][31] == "alpha" && rows[i][1] == kappa && rows[i][2] == "0.2")
        return std::stod(rows[i][9]);
    }
    return std::nan("");
  };
  EXPECT_LT(std::abs(fy_at("0.1")), std::abs(fy_at("0")));
  // A non-finite fixed value is refused.
  const CliResult bad = run("mf-curves " + tir_ + " --kappa 0,nan --out " + out.string());
  EXPECT_NE(bad.status, 0) << bad.err;
  EXPECT_NE(bad.err.find("--kappa"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace bt::mf

namespace bt::mf {
namespace {

// The MF 6.1 example file without PCX1 and PDX1 (the longitudinal shape and peak).
std::string tir_without_pcx1_pdx1(const fs::path& dir) {
  std::ifstream in(src_dir() + "/examples/tir/MagicFormula61_Parameters.tir");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("PCX1 ", 0) == 0 || line.rfind("PDX1 ", 0) == 0) continue;
    out << line << "\n";
  }
  const fs::path p = dir / "no_pcx1_pdx1.tir";
  std::ofstream(p) << out.str();
  return p.string();
}

TEST_F(MfCli, DefaultedCoefficientsAreListedAndRefusedWhenStrict) {
  const std::string grid = src_dir() + "/examples/mf_grid.csv";
  const fs::path out = dir_ / "out.csv";
  // The complete example file: no force or moment coefficient defaulted.
  CliResult r = run("mf-eval " + tir_ + " -i " + grid + " -o " + out.string() + " --strict");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("force/moment coefficient"), std::string::npos) << r.err;
  fs::remove(out);
  const std::string tir = tir_without_pcx1_pdx1(dir_);
  // Listed on stderr (once), evaluated with the defaults.
  r = run("mf-eval " + tir + " -i " + grid + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(tir + ": 2 force/moment coefficient(s) of its FITTYP 61 (MF 6.1) "
                             "equations are not in the file, defaults used: "
                             "[LONGITUDINAL_COEFFICIENTS] PCX1 = 0, [LONGITUDINAL_COEFFICIENTS] "
                             "PDX1 = 0"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("PCX1"), r.err.rfind("PCX1")) << "listed more than once: " << r.err;
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
  // Strict: refused with the file and the keys, exit 2, no output.
  r = run("mf-eval " + tir + " -i " + grid + " -o " + out.string() + " --strict");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(tir + ": strict: 2 coefficient(s) that FITTYP 61 (MF 6.1) needs are "
                             "missing: [LONGITUDINAL_COEFFICIENTS] PCX1 = 0, "
                             "[LONGITUDINAL_COEFFICIENTS] PDX1 = 0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(MfCli, NonFiniteResultNamesTheRowAndTheCoefficientOrInput) {
  const fs::path grid = dir_ / "grid.csv";
  const fs::path out = dir_ / "out.csv";
  std::ofstream(grid) << "Fz_N,kappa,alpha_rad,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n"
                      << "4000,0.05,0.02,0,0,16,0,0\n"
                      << "4000,0.05,0.02,0,0,16,0,1e200\n";
  // A spin rate far beyond anything physical: the free radius overflows.
  CliResult r = run("mf-eval " + tir_ + " -i " + grid.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("grid.csv: data row 2: non-finite result"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stage 'spin and rolling radius'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("input omega_radps = 1e+200 (finite at 0)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A coefficient that overflows the rolling resistance moment.
  std::ifstream in(tir_);
  std::ostringstream text;
  std::string line;
  while (std::getline(in, line)) {
    text << (line.rfind("QSY1 ", 0) == 0 ? std::string("QSY1 = 1e308") : line) << "\n";
  }
  const fs::path tir = dir_ / "huge_qsy1.tir";
  std::ofstream(tir) << text.str();
  r = run("mf-eval " + tir.string() + " -i " + grid.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("grid.csv: data row 1: non-finite result (My_Nm = -inf)"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("stage 'overturning and rolling moments' gave My = -inf"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("[ROLLING_COEFFICIENTS] QSY1 = 1e+308 (finite at its default 0)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace bt::mf

// The mf-eval input grid parser (the entry point the program and the fuzz targets use):
// columns in any order, comments and blank lines skipped, errors with file:line:column.
#include "magicformula/mf_input_grid.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace bt::mf {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_input_grid_text(text, "g.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MfInputGrid, ReadsColumnsInAnyOrder) {
  const MfInputGrid g = parse_input_grid_text(
      "# comment\n\nomega_radps,p_Pa,Vx_mps,phit_1pm,gamma_rad,alpha_rad,kappa,Fz_N\n"
      "8,7,6,5,4,3,2,1\n",
      "g.csv");
  ASSERT_EQ(g.size(), 1u);
  const MfInput in = g.input(0);
  EXPECT_EQ(in.Fz_N, 1.0);
  EXPECT_EQ(in.kappa, 2.0);
  EXPECT_EQ(in.alpha_rad, 3.0);
  EXPECT_EQ(in.gamma_rad, 4.0);
  EXPECT_EQ(in.phit_1pm, 5.0);
  EXPECT_EQ(in.Vx_mps, 6.0);
  EXPECT_EQ(in.p_Pa, 7.0);
  EXPECT_EQ(in.omega_radps, 8.0);
}

TEST(MfInputGrid, ErrorsNameLineAndColumn) {
  const std::string h = "Fz_N,kappa,alpha_rad,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n";
  EXPECT_EQ(error_of(""), "g.csv: empty input grid (no header line)");
  EXPECT_EQ(error_of(h + "1,2,3\n"), "g.csv:2: expected 8 columns, found 3");
  EXPECT_EQ(error_of(h + "1,2,nan,0,0,0,0,0\n"),
            "g.csv:2:3: column 'alpha_rad': expected a finite number, got 'nan'");
  EXPECT_EQ(error_of(h + "-1,0,0,0,0,0,0,0\n"), "g.csv:2:1: column 'Fz_N': must be >= 0, got '-1'");
  EXPECT_EQ(error_of("Fz_N,Fz_N\n"), "g.csv:1:2: duplicate column 'Fz_N'");
  EXPECT_EQ(error_of("Fz_N\n"), "g.csv:1: missing column 'kappa'");
}

}  // namespace
}  // namespace bt::mf

// The .tir reader: every shipped property file loads with the right version; keys are
// looked up per section; [UNITS] converts to SI; tables (braced and bare rows) are read;
// malformed files fail with the file, line and key in the message.
#include "magicformula/mf_tir_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "magicformula/mf_model.h"

namespace bt::mf {
namespace {

std::string data_dir() {
  const char* src = std::getenv("BT_SOURCE_DIR");
  const std::string root = src ? src : BT_SOURCE_DIR;
  return root + "/examples/tir";
}

// A minimal valid MF 6.1 file body; tests append or replace lines.
std::string minimal(const std::string& extra = "", const std::string& model = "FITTYP = 61") {
  return "[MDI_HEADER]\nFILE_TYPE = 'tir'\n[UNITS]\nLENGTH = 'meter'\nFORCE = 'newton'\n"
         "ANGLE = 'radians'\nMASS = 'kg'\nTIME = 'second'\n[MODEL]\n" +
         model +
         "\nLONGVL = 16.7\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\nWIDTH = 0.2\n"
         "[OPERATING_CONDITIONS]\nINFLPRES = 220000\nNOMPRES = 220000\n"
         "[INERTIA]\nMASS = 9.5 $ tyre mass\n[VERTICAL]\nFNOMIN = 4000\n"
         "VERTICAL_STIFFNESS = 200000\n" +
         extra;
}

std::string error_of(const std::string& text) {
  try {
    params_from_tir(parse_tir_text(text, "bad.tir"));
  } catch (const TirError& e) {
    return e.what();
  }
  return "";
}

TEST(TirReader, EveryShippedFileLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(data_dir())) {
    if (e.path().extension() != ".tir") continue;
    SCOPED_TRACE(e.path().string());
    const MfParams p = load_tir(e.path().string());
    EXPECT_GT(p.UNLOADED_RADIUS, 0.1);
    EXPECT_GT(p.FNOMIN, 100.0);
    EXPECT_GT(p.VERTICAL_STIFFNESS, 1e4);
    EXPECT_NE(p.PCY1, 0.0);
    EXPECT_NE(p.PDX1, 0.0);
    ++n;
  }
  EXPECT_EQ(n, 7);
}

TEST(TirReader, VersionDetection) {
  const std::string d = data_dir();
  EXPECT_EQ(load_tir(d + "/MagicFormula52_Parameters.tir").version, MfVersion::mf52);
  EXPECT_EQ(load_tir(d + "/MagicFormula61_Parameters.tir").version, MfVersion::mf61);
  EXPECT_EQ(load_tir(d + "/MagicFormula62_Parameters.tir").version, MfVersion::mf62);
  // PAC2002 files without FITTYP: identified by PROPERTY_FILE_FORMAT.
  const MfParams h = load_tir(d + "/chrono_HMMWV_Pac02Tire.tir");
  EXPECT_EQ(h.version, MfVersion::mf52);
  EXPECT_EQ(h.fittyp, 0);
  EXPECT_EQ(h.property_file_format, "PAC2002");
  // FITTYP 5 ('MF-TYRE 5.0') with PAC2002: the 5.x family.
  EXPECT_EQ(load_tir(d + "/chrono_335_65R22_5_G275MSA_60psi.tir").version, MfVersion::mf52);
  EXPECT_EQ(load_tir(d + "/MagicFormula62_Parameters.tir").side, TyreSide::right);
  EXPECT_EQ(h.side, TyreSide::left);
}

TEST(TirReader, KnownValuesOfTheMf62File) {
  const MfParams p = load_tir(data_dir() + "/MagicFormula62_Parameters.tir");
  EXPECT_DOUBLE_EQ(p.UNLOADED_RADIUS, 0.3943);
  EXPECT_DOUBLE_EQ(p.FNOMIN, 6752);
  EXPECT_DOUBLE_EQ(p.PKY1, -28.3155);
  EXPECT_DOUBLE_EQ(p.QSX14, 0.0);
  EXPECT_DOUBLE_EQ(p.PDXP1, 0.4);
  EXPECT_DOUBLE_EQ(p.FZMAX, 18000);
  EXPECT_DOUBLE_EQ(p.ALPMIN, -0.96);
  EXPECT_DOUBLE_EQ(p.MASS, 17.451);  // [INERTIA] MASS, not [UNITS] MASS = 'kg'
  EXPECT_DOUBLE_EQ(p.NOMPRES, 260000);
  ASSERT_NE(p.find("RBY4"), nullptr);
  EXPECT_DOUBLE_EQ(*p.find("RBY4"), 1747.3832);
  EXPECT_EQ(p.find("NOT_A_KEY"), nullptr);
}

TEST(TirReader, AbsentCoefficientsTakePublishedDefaults) {
  const MfParams p = params_from_tir(parse_tir_text(minimal(), "m.tir"));
  EXPECT_DOUBLE_EQ(p.LMUY, 1.0);  // scaling factors default to 1
  EXPECT_DOUBLE_EQ(p.LMUV, 0.0);
  EXPECT_DOUBLE_EQ(p.PKY4, 2.0);  // reduces the 6.1 Kya to the 5.2 form
  EXPECT_DOUBLE_EQ(p.Q_RE0, 1.0);
  EXPECT_DOUBLE_EQ(p.QDTP1, 10.0);  // MF-Tyre turn-slip defaults
  EXPECT_DOUBLE_EQ(p.PHYP4, -4.0);
  EXPECT_TRUE(std::isinf(p.FZMAX));  // no range: no limit
  EXPECT_DOUBLE_EQ(p.PCX1, 0.0);
}

TEST(TirReader, UnitsAreConvertedToSi) {
  const std::string text =
      "[UNITS]\nLENGTH = 'mm'\nFORCE = 'kN'\nANGLE = 'degree'\nMASS = 'gram'\n"
      "TIME = 'second'\n[MODEL]\nFITTYP = 62\nLONGVL = 16700\n[DIMENSION]\n"
      "UNLOADED_RADIUS = 300\n[OPERATING_CONDITIONS]\nNOMPRES = 0.22\n[INERTIA]\nMASS = 9500\n"
      "[VERTICAL]\nFNOMIN = 4\nVERTICAL_STIFFNESS = 0.2\n[SLIP_ANGLE_RANGE]\nALPMAX = 90\n"
      "[VERTICAL_FORCE_RANGE]\nFZMAX = 10\n";
  const MfParams p = params_from_tir(parse_tir_text(text, "u.tir"));
  EXPECT_DOUBLE_EQ(p.UNLOADED_RADIUS, 0.3);
  EXPECT_DOUBLE_EQ(p.LONGVL, 16.7);
  EXPECT_DOUBLE_EQ(p.FNOMIN, 4000.0);
  EXPECT_NEAR(p.VERTICAL_STIFFNESS, 200000.0, 1e-6);
  EXPECT_NEAR(p.ALPMAX, std::numbers::pi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(p.FZMAX, 10000.0);
  EXPECT_DOUBLE_EQ(p.MASS, 9.5);
  // Pressure without a PRESSURE unit: force/length^2 = kN/mm^2 = 1e9 Pa.
  EXPECT_NEAR(p.NOMPRES, 0.22e9, 1.0);
}

TEST(TirReader, BareAndBracedTables) {
  const MfParams truck = load_tir(data_dir() + "/chrono_335_65R22_5_G275MSA_60psi.tir");
  // The file repeats [DEFLECTION_LOAD_CURVE]; the later table wins, like a repeated key.
  ASSERT_EQ(truck.deflection_table_m.size(), 3u);
  EXPECT_DOUBLE_EQ(truck.deflection_table_m[1], 0.032998745);
  EXPECT_DOUBLE_EQ(truck.deflection_load_N[2], 30150.51178);
  ASSERT_EQ(truck.bottoming_table_m.size(), 3u);
  EXPECT_DOUBLE_EQ(truck.bottoming_load_N[2], 563080.0);
  const TirDocument doc = parse_tir_file(data_dir() + "/chrono_335_65R22_5_G275MSA_60psi.tir");
  const TirSection* shape = doc.find("shape");
  ASSERT_NE(shape, nullptr);
  ASSERT_EQ(shape->table.size(), 10u);  // bare numeric rows
  EXPECT_DOUBLE_EQ(shape->table[9][0], 0.9);
  EXPECT_EQ(doc.find("DEFLECTION_LOAD_CURVE")->table_columns,
            (std::vector<std::string>{"PEN", "FZ"}));
}

TEST(TirReader, QuotedStringsAndComments) {
  const TirDocument d = parse_tir_text(
      "! comment line\n[MODEL]\nTYRESIDE = 'RIGHT' $ side\nNAME = 'a $ b ! c'\n"
      "X = 1.5D+00 ! Fortran exponent\n",
      "q.tir");
  EXPECT_EQ(d.value("model", "tyreside")->text, "RIGHT");
  EXPECT_EQ(d.value("MODEL", "NAME")->text, "a $ b ! c");
  EXPECT_EQ(d.value("MODEL", "X")->text, "1.5D+00");
  EXPECT_EQ(d.value("MODEL", "X")->line, 5);
}

TEST(TirReader, MalformedFilesNameFileLineAndKey) {
  EXPECT_EQ(error_of(minimal("FREFF = abc\n")),
            "bad.tir:23: [VERTICAL] FREFF: expected a number, got 'abc'");
  EXPECT_EQ(error_of(minimal("", "FITTYP = 7")),
            "bad.tir:10: [MODEL] FITTYP: unsupported Magic Formula version 7 (supported: 5, 6, "
            "21 = MF 5.x/PAC2002; 61 = MF 6.1; 62 = MF 6.2)");
  EXPECT_EQ(error_of(minimal("[SCALING_COEFFICIENTS\n")), "bad.tir:23: section header without ']'");
  EXPECT_EQ(error_of(minimal("Q_RE0 = 'open\n")), "bad.tir:23: unterminated quoted string");
  EXPECT_EQ(error_of(minimal("this is not a line\n")),
            "bad.tir:23: [VERTICAL] cannot parse line 'this is not a line'");
  EXPECT_EQ(error_of(minimal("[VERTICAL_FORCE_RANGE]\nFZMIN = 500\nFZMAX = 100\n")),
            "bad.tir:25: [VERTICAL_FORCE_RANGE] FZMAX: must be >= FZMIN");
  EXPECT_EQ(error_of(minimal("", "PROPERTY_FILE_FORMAT = 'USER'")),
            "bad.tir:10: [MODEL] PROPERTY_FILE_FORMAT: 'USER' does not identify a Magic Formula "
            "version and FITTYP is absent");
  EXPECT_EQ(error_of(minimal("[UNITS]\nLENGTH = 'furlong'\n")),
            "bad.tir:24: [UNITS] LENGTH: unknown unit 'furlong'");
  std::string no_r0 = minimal();
  no_r0.replace(no_r0.find("UNLOADED_RADIUS = 0.3"), 21, "UNLOADED_RADIUS = 0");
  EXPECT_EQ(error_of(no_r0), "bad.tir:13: [DIMENSION] UNLOADED_RADIUS: must be > 0");
  std::string no_fz0 = minimal();
  no_fz0.replace(no_fz0.find("FNOMIN = 4000\n"), 14, "");
  EXPECT_EQ(error_of(no_fz0), "bad.tir:20: [VERTICAL] FNOMIN: missing (required, > 0)");
  EXPECT_EQ(error_of(minimal("[DEFLECTION_LOAD_CURVE]\n{pen fz}\n0 0\n0.01 1000\n0.005 2000\n")),
            "bad.tir:27: [DEFLECTION_LOAD_CURVE] penetration values must increase");
  EXPECT_EQ(error_of(minimal("[SHAPE]\n1 0\n1 0.2 0.3\n")),
            "bad.tir:25: [SHAPE] table row has 3 values, expected 2");
  try {
    load_tir("/nonexistent/x.tir");
    FAIL();
  } catch (const TirError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.tir: cannot open tyre property file");
  }
}

}  // namespace
}  // namespace bt::mf

namespace bt::mf {
namespace {

// Which absent coefficients are listed: the reference files of each version give every
// force and moment coefficient their equations use; a file without PCX1/PDX1 lists
// exactly those; a PAC2002 file missing nine lists those nine.
TEST(MfTirDefaults, ListsTheForceAndMomentCoefficientsAFileLeavesOut) {
  const std::string dir = std::string(BT_SOURCE_DIR) + "/examples/tir/";
  for (const char* f : {"MagicFormula61_Parameters.tir", "MagicFormula62_Parameters.tir",
                        "MagicFormula52_Parameters.tir", "chrono_HMMWV_Pac02Tire.tir"}) {
    EXPECT_TRUE(load_tir(dir + f).defaulted_required.empty()) << f;
  }
  const MfParams trunk = load_tir(dir + "chrono_335_65R22_5_G275MSA_60psi.tir");
  EXPECT_EQ(trunk.defaulted_required.size(), 9u);
  std::ifstream in(dir + "MagicFormula61_Parameters.tir");
  std::ostringstream text;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("PCX1 ", 0) != 0 && line.rfind("PDX1 ", 0) != 0) text << line << "\n";
  }
  const MfParams p = params_from_tir(parse_tir_text(text.str(), "cut.tir"));
  EXPECT_EQ(p.defaulted_required,
            (std::vector<std::string>{"[LONGITUDINAL_COEFFICIENTS] PCX1 = 0",
                                      "[LONGITUDINAL_COEFFICIENTS] PDX1 = 0"}));
  // What those defaults do: F_x at nominal load collapses (why strict mode exists).
  MfInput nominal;
  nominal.Fz_N = p.FNOMIN;
  nominal.kappa = 0.1;
  nominal.Vx_mps = 16.7;
  const double full =
      MfModel(load_tir(dir + "MagicFormula61_Parameters.tir")).evaluate(nominal).Fx_N;
  EXPECT_LT(std::abs(MfModel(p).evaluate(nominal).Fx_N), 0.1 * std::abs(full));
}

}  // namespace
}  // namespace bt::mf

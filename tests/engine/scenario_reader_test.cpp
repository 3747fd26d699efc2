// Every error path of scenario reading names the file, the line and the dotted key;
// --set overrides; unknown sections and keys are rejected.
#include "engine/scenario_reader.h"

#include <gtest/gtest.h>

#include <string>

#include "engine/simulation.h"

namespace bt::engine {
namespace {

// Builds a whole simulation from text (reads and validates every section) and returns
// the error message, or "" when it loads.
std::string load_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    ScenarioDocument doc = ScenarioDocument::from_string(text, "case.toml");
    for (const auto& s : sets) doc.apply_override(s);
    Simulation sim(doc);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioReader, ValidScenarioLoads) {
  EXPECT_EQ(load_error("[scenario]\nkind = \"drop\"\nduration_s = 0.01\n"), "");
  EXPECT_EQ(load_error(""), "");  // every key has a default
}

TEST(ScenarioReader, UnknownKeyNamesFileLineAndKey) {
  EXPECT_EQ(load_error("[scenario]\nkind = \"drop\"\n\n[rig]\nmass_kg = 20\nmas_kg = 3\n"),
            "case.toml:6: unknown key 'rig.mas_kg'");
  EXPECT_EQ(load_error("[rig.z]\nmotion = \"free\"\nstart = 1\n"),
            "case.toml:3: unknown key 'rig.z.start'");
  EXPECT_EQ(load_error("[tyre]\nmodel = \"spring\"\nstiffnes_Npm = 1\n"),
            "case.toml:3: unknown key 'tyre.stiffnes_Npm'");
}

TEST(ScenarioReader, UnknownSection) {
  EXPECT_EQ(load_error("[scenario]\nkind = \"drop\"\n[outputs]\ndir = \"x\"\n"),
            "case.toml:3: unknown section or key 'outputs'");
  // A section only an override makes has no line of the file: tagged as overrides are.
  EXPECT_EQ(load_error("[scenario]\nkind = \"drop\"\n", {"outputs.dir=x"}),
            "case.toml (--set): unknown section or key 'outputs'");
}

TEST(ScenarioReader, WrongType) {
  EXPECT_EQ(load_error("[scenario]\nduration_s = \"long\"\n"),
            "case.toml:2: key 'scenario.duration_s': expected a number, got string");
  EXPECT_EQ(load_error("[output]\nelements = 1\n"),
            "case.toml:2: key 'output.elements': expected true or false, got integer");
  EXPECT_EQ(load_error("[output]\nevery_n_steps = 2.5\n"),
            "case.toml:2: key 'output.every_n_steps': expected an integer, got float");
  EXPECT_EQ(load_error("[rig]\nz = 3\n"),
            "case.toml:2: key 'rig.z': expected a table, got integer");
  EXPECT_EQ(load_error("rig = 3\n"), "case.toml:1: 'rig' must be a section");
}

// A range is one interval: the check accepts exactly its members and the message
// prints it, including which ends are open.
TEST(ScenarioReader, RangeIsOneIntervalForCheckAndMessage) {
  EXPECT_EQ(Range::positive().text(), "(0, inf)");
  EXPECT_EQ(Range::non_negative().text(), "[0, inf)");
  EXPECT_EQ(Range::closed(-90, 90).text(), "[-90, 90]");
  EXPECT_EQ(Range::closed_open(0, 90).text(), "[0, 90)");
  EXPECT_EQ(Range::open(0, 0.01).text(), "(0, 0.01)");
  EXPECT_EQ(Range{}.text(), "(-inf, inf)");
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_TRUE(Range::non_negative().contains(0.0));
  EXPECT_TRUE(Range::closed_open(0, 90).contains(0.0));
  EXPECT_FALSE(Range::closed_open(0, 90).contains(90.0));
  EXPECT_TRUE(Range::closed(0, 90).contains(90.0));
  EXPECT_FALSE(Range::open(0, 0.01).contains(0.01));
  // Both sides of a boundary give the same message (the documented interval).
  const std::string beam = "[tyre]\nmodel = \"beam\"\n";
  EXPECT_EQ(load_error(beam + "green_tol = 0.01\n"),
            "case.toml:3: key 'tyre.green_tol': value 0.01 is outside (0, 0.01)");
  EXPECT_EQ(load_error(beam + "green_tol = 0.5\n"),
            "case.toml:3: key 'tyre.green_tol': value 0.5 is outside (0, 0.01)");
  EXPECT_EQ(load_error(beam + "green_tol = 0\n"),
            "case.toml:3: key 'tyre.green_tol': value 0 is outside (0, 0.01)");
}

TEST(ScenarioReader, OutOfRangeAndBadChoices) {
  EXPECT_EQ(load_error("[integrator]\nbeta = 0.7\n"),
            "case.toml:2: key 'integrator.beta': value 0.7 is outside [0, 0.5]");
  EXPECT_EQ(load_error("[rig]\nmass_kg = 0\n"),
            "case.toml:2: key 'rig.mass_kg': value 0 is outside (0, inf)");
  EXPECT_EQ(load_error("[tyre]\nstiffness_Npm = -5\n"),
            "case.toml:2: key 'tyre.stiffness_Npm': value -5 is outside (0, inf)");
  EXPECT_EQ(load_error("[scenario]\nkind = \"roll\"\n"),
            "case.toml:2: key 'scenario.kind': \"roll\" is not one of \"drop\" | \"pull\" | "
            "\"spin_up\"");
  EXPECT_EQ(load_error("[rig.phi]\nmotion = \"spin\"\n"),
            "case.toml:2: key 'rig.phi.motion': \"spin\" is not one of \"free\" | \"fixed\" | "
            "\"rate\" | \"ramp\" | \"table\"");
  // The list of models grows as models are added; the start of the message is fixed.
  EXPECT_EQ(load_error("[tyre]\nmodel = \"brush\"\n")
                .rfind("case.toml:2: key 'tyre.model': \"brush\" is not a tyre model", 0),
            0u);
}

TEST(ScenarioReader, ConsistencyChecksAcrossKeys) {
  EXPECT_EQ(load_error("[scenario]\nduration_s = 0.01\ndt_s = 0.1\n"),
            "case.toml:3: key 'scenario.dt_s': is longer than duration_s");
  EXPECT_EQ(load_error("[scenario]\nduration_s = 0.0105\ndt_s = 0.001\n"),
            "case.toml:2: key 'scenario.duration_s': is not a whole number of dt_s steps");
  EXPECT_EQ(load_error("[rig.x]\nmotion = \"fixed\"\nvelocity_mps = 1\n"),
            "case.toml:3: key 'rig.x.velocity_mps': must be 0 with motion = \"fixed\" (use "
            "motion = \"rate\" or \"free\")");
  EXPECT_EQ(load_error("[rig.x]\nmotion = \"rate\"\nramp_start_s = 1\n"),
            "case.toml:3: key 'rig.x.ramp_start_s': is only used with motion = \"ramp\"");
  EXPECT_EQ(load_error("[rig]\nsettle = true\n[rig.z]\nmotion = \"fixed\"\n"),
            "case.toml:2: key 'rig.settle': needs rig.z.motion = \"free\"");
  EXPECT_EQ(load_error("[output]\nelements = true\n"),
            "case.toml:2: key 'output.elements': the \"spring\" tyre has no per-element results");
  EXPECT_EQ(load_error("[output]\nelements_t_start_s = 0.5\nelements_t_end_s = 0.2\n"),
            "case.toml:3: key 'output.elements_t_end_s': is before elements_t_start_s");
}

TEST(ScenarioReader, TomlSyntaxErrorNamesLine) {
  const std::string e = load_error("[scenario]\nkind = \"drop\"\nduration_s = = 1\n");
  EXPECT_EQ(e.rfind("case.toml:3: TOML syntax error: ", 0), 0u) << e;
}

TEST(ScenarioReader, MissingFile) {
  try {
    ScenarioDocument::from_file("/nonexistent/dir/none.toml");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/none.toml: cannot open scenario file");
  }
}

TEST(ScenarioReader, OverridesFromTheCommandLine) {
  ScenarioDocument doc = ScenarioDocument::from_string("[rig]\nmass_kg = 20\n", "case.toml");
  doc.apply_override("rig.mass_kg=31.5");
  doc.apply_override("tyre.model=spring");  // an unquoted string
  doc.apply_override("rig.z.initial_m=0.4");
  Simulation sim(doc);
  EXPECT_DOUBLE_EQ(sim.rig_params().mass_kg, 31.5);
  EXPECT_DOUBLE_EQ(sim.rig_params().q[2].initial, 0.4);
  // An overridden value carries no line: errors say it came from --set.
  EXPECT_EQ(load_error("[rig]\nmass_kg = 20\n", {"rig.mass_kg=-1"}),
            "case.toml (--set): key 'rig.mass_kg': value -1 is outside (0, inf)");
  EXPECT_EQ(load_error("", {"rig.mas_kg=1"}), "case.toml (--set): unknown key 'rig.mas_kg'");
  EXPECT_EQ(load_error("", {"mass_kg=1"}), "--set 'mass_kg=1': key must be section.key");
  EXPECT_EQ(load_error("", {"rig.mass_kg"}), "--set 'rig.mass_kg': expected section.key=value");
}

}  // namespace
}  // namespace bt::engine

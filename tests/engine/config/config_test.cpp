// Config loading: defaults, units, overrides, the resolved round trip, and one test per error
// class checking that the message names the file, the line and the dotted key.
#include "engine/config/config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "engine/core/errors.hpp"

namespace aggfit::testing {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    Config::from_yaml(yaml, "case.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

std::string override_error(const std::string& assignment, const std::string& source = "--set") {
  try {
    Config c;
    c.apply_override(assignment, source);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Config, DefaultsAreMODELSection1) {
  Config c;
  EXPECT_EQ(c.number("material.shear_modulus"), 3.1e10);
  EXPECT_EQ(c.number("material.poisson_ratio"), 0.17);
  EXPECT_EQ(c.number("material.density"), 2200.0);
  EXPECT_EQ(c.number("material.restitution"), 0.85);
  EXPECT_EQ(c.number("material.friction"), 0.4);
  EXPECT_EQ(c.number("material.rolling_friction"), 0.01);
  EXPECT_EQ(c.number("particles.diameter"), 400e-9);
  EXPECT_EQ(c.number("substrate.youngs_modulus"), 6.3e10);
  EXPECT_EQ(c.number("punch.youngs_modulus"), 2.1e11);
  EXPECT_EQ(c.number("punch.diameter"), 50e-6);
  EXPECT_EQ(c.number("time.rayleigh_fraction"), 0.2);
  EXPECT_EQ(c.number("damping.global"), 0.0);
}

// configs/paper.yaml is the built-in defaults written out, with one exception: the paper
// aggregate's bond creation gap (MODEL.md §8: coordination 8 +- 0.5 on the shipped aggregate;
// the built-in default stays MODEL.md §3's 0.01 x).
TEST(Config, PaperYamlHoldsExactlyTheDefaultsButTheCreationGap) {
  const Config shipped = Config::from_file(AGGFIT_SOURCE_DIR "/configs/paper.yaml");
  EXPECT_EQ(shipped.number("bond.create_gap"), 32e-9);
  Config defaults;
  EXPECT_EQ(defaults.number("bond.create_gap"), 4e-9);
  defaults.set_number("bond.create_gap", 32e-9);
  EXPECT_EQ(shipped.to_yaml(), defaults.to_yaml());
}

TEST(Config, ReadsUnitsAndPlainSiNumbers) {
  const Config c = Config::from_yaml(
      "particles: {diameter: 0.5 um}\nmaterial: {density: 2.2 g/cm^3, shear_modulus: 31 GPa}\n"
      "gravity: [0, 0, -9.81 m/s^2]\nneighbor: {skin: 3e-8}\n",
      "units.yaml");
  EXPECT_DOUBLE_EQ(c.number("particles.diameter"), 0.5e-6);
  EXPECT_DOUBLE_EQ(c.number("material.density"), 2200.0);
  EXPECT_DOUBLE_EQ(c.number("material.shear_modulus"), 3.1e10);
  EXPECT_DOUBLE_EQ(c.vector3("gravity").z, -9.81);
  EXPECT_EQ(c.number("neighbor.skin"), 3e-8);
}

TEST(Config, UnknownKeyNamesFileLineKeyAndSuggestion) {
  EXPECT_EQ(error_of("material:\n  density: 2200\n  sheer_modulus: 3e10\n"),
            "case.yaml:3: material.sheer_modulus: unknown key (did you mean 'shear_modulus'?)");
  EXPECT_EQ(error_of("bogus_section: 1\n"), "case.yaml:1: bogus_section: unknown key");
}

TEST(Config, AKeyGivenTwiceIsAnError) {
  EXPECT_EQ(error_of("bond: {radius: 10 nm}\nbond: {radius: 30 nm}\n"),
            "case.yaml:2: bond: given twice (the second would silently win)");
  EXPECT_EQ(error_of("bond:\n  radius: 10 nm\n  radius: 30 nm\n"),
            "case.yaml:3: bond.radius: given twice (the second would silently win)");
}

TEST(Config, WrongTypeNamesTheKey) {
  EXPECT_EQ(error_of("material:\n  density: [1, 2]\n"),
            "case.yaml:2: material.density: expected a number");
  EXPECT_EQ(error_of("parallel: {threads: 1.5}\n"),
            "case.yaml:1: parallel.threads: '1.5' is not an integer");
  EXPECT_EQ(error_of("material: 5\n"), "case.yaml:1: material: expected a section of keys");
  EXPECT_EQ(error_of("simulate: {walls: [{reverse: maybe}]}\n"),
            "case.yaml:1: simulate.walls.0.reverse: expected true or false");
  EXPECT_EQ(error_of("simulate: {source: file}\n"),
            "case.yaml:1: simulate.source: 'file' is not one of: packing, table, lattice");
}

TEST(Config, BadUnitNamesTheKeyAndTheDimension) {
  EXPECT_EQ(error_of("particles:\n  diameter: 400 Pa\n"),
            "case.yaml:2: particles.diameter: unit 'Pa' is a pressure (Pa), expected a length (m)");
  EXPECT_EQ(error_of("particles:\n  diameter: 400 parsecs\n"),
            "case.yaml:2: particles.diameter: unknown unit 'parsecs'");
}

TEST(Config, OutOfRangeNamesTheKeyAndTheRule) {
  EXPECT_EQ(error_of("material: {poisson_ratio: 0.7}\n"),
            "case.yaml:1: material.poisson_ratio: 0.7: must be in [0, 0.5)");
  EXPECT_EQ(error_of("material:\n  restitution: 0\n"),
            "case.yaml:2: material.restitution: 0: must be in (0, 1]");
  EXPECT_EQ(error_of("particles: {diameter: -1 nm}\n"),
            "case.yaml:1: particles.diameter: -1e-09: must be > 0");
  EXPECT_EQ(
      error_of("simulate:\n  walls:\n    - name: a\n    - velocity: [0, 0]\n"),
      "case.yaml:4: simulate.walls.1.velocity: expected a list of three numbers, e.g. [0, 0, 1]");
}

TEST(Config, YamlSyntaxErrorNamesFileAndLine) {
  const std::string e = error_of("material:\n  density: [1, 2\n");
  EXPECT_EQ(e.rfind("case.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Config, MissingFileIsAnError) {
  try {
    Config::from_file("/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: cannot open config file (no such file)");
  }
}

TEST(Config, OverridesSetAnyKeyIncludingListItems) {
  Config c;
  c.apply_override("particles.diameter=250 nm");
  EXPECT_DOUBLE_EQ(c.number("particles.diameter"), 250e-9);
  c.apply_override("simulate.walls.0.velocity=[0, 0, -1 m/s]");  // appends item 0
  EXPECT_EQ(c.list_size("simulate.walls"), 1u);
  EXPECT_EQ(c.vector3("simulate.walls.0.velocity").z, -1.0);
  EXPECT_EQ(c.text("simulate.walls.0.material"), "substrate") << "defaults filled";
  c.apply_override("simulate.walls.1={name: lid, travel: 2 um}");
  EXPECT_EQ(c.text("simulate.walls.1.name"), "lid");
  EXPECT_DOUBLE_EQ(c.number("simulate.walls.1.travel"), 2e-6);
}

TEST(Config, OverrideErrorsNameTheKey) {
  EXPECT_EQ(override_error("material.sheer_modulus=1"),
            "--set: material.sheer_modulus: unknown key (did you mean 'shear_modulus'?)");
  EXPECT_EQ(override_error("material.density=-5"), "--set: material.density: -5: must be > 0");
  EXPECT_EQ(override_error("particles.diameter=3 s"),
            "--set: particles.diameter: unit 's' is a time (s), expected a length (m)");
  EXPECT_EQ(override_error("simulate.walls.3.name=x"),
            "--set: simulate.walls.3: list index must be 0..0 (0 appends an item)");
  EXPECT_EQ(override_error("no_equals_sign"), "--set 'no_equals_sign': expected dotted.key=value");
  // An override from elsewhere (the Python module's config[key] = value) names its source.
  EXPECT_EQ(override_error("material.density=-5", "aggfit.Config"),
            "aggfit.Config: material.density: -5: must be > 0");
  EXPECT_EQ(override_error("material.sheer_modulus=1", "aggfit.Config"),
            "aggfit.Config: material.sheer_modulus: unknown key (did you mean 'shear_modulus'?)");
}

TEST(Config, ResolvedYamlRoundTripsBitForBit) {
  Config c = Config::from_yaml(
      "particles: {diameter: 0.1234567890123 um}\nsimulate:\n  walls:\n"
      "    - {name: lid, velocity: [0, 0, -0.3 m/s], reverse: true}\n",
      "rt.yaml");
  c.set_number("material.friction", 1.0 / 3.0);
  const std::string text = c.to_yaml();
  const Config back = Config::from_yaml(text, "resolved.yaml");
  EXPECT_EQ(back.to_yaml(), text);
  EXPECT_EQ(back.number("material.friction"), 1.0 / 3.0);
  EXPECT_EQ(back.number("particles.diameter"), c.number("particles.diameter"));
  EXPECT_EQ(back.vector3("simulate.walls.0.velocity"), c.vector3("simulate.walls.0.velocity"));
  EXPECT_TRUE(back.boolean("simulate.walls.0.reverse"));
}

TEST(Config, SetNumberChecksTheRule) {
  Config c;
  EXPECT_THROW(c.set_number("material.poisson_ratio", 0.5), ConfigError);
  EXPECT_THROW(c.set_number("parallel.threads", 2), ConfigError) << "not a number key";
  EXPECT_THROW(c.set_number("no.such.key", 1), ConfigError);
  EXPECT_TRUE(c.is_number("material.density"));
  EXPECT_FALSE(c.is_number("simulate.source"));
}

}  // namespace
}  // namespace aggfit::testing

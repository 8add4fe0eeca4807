// The schema as the layers compose it (calibrate/schema.hpp): the engine owns the model, the
// layers above add study sections only, and a config loads against the schema of the layer that
// reads it.
#include "calibrate/schema.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/protocol/indentation.hpp"

namespace aggfit::testing {
namespace {

TEST(Schema, TheLayersAboveTheEngineAddOnlyStudySections) {
  const SchemaNode& engine = engine_schema();
  const SchemaNode& full = aggfit_schema();
  for (const char* name : {"import", "synthetic", "calibration", "sweep"}) {
    EXPECT_EQ(engine.child(name), nullptr) << name << " is not the engine's";
    ASSERT_NE(full.child(name), nullptr) << name;
    EXPECT_TRUE(full.child(name)->study) << name;
  }
  // The model is the engine's, key for key and in the same order: a model hash or the
  // similarity transform cannot depend on which layer loaded the config.
  const auto engine_model = model_numbers(engine);
  const auto full_model = model_numbers(full);
  ASSERT_EQ(engine_model.size(), full_model.size());
  for (std::size_t k = 0; k < engine_model.size(); ++k)
    EXPECT_EQ(engine_model[k].first, full_model[k].first);
  // The engine's sections keep their order; the layers' follow.
  for (std::size_t k = 0; k < engine.children.size(); ++k)
    EXPECT_EQ(full.children[k].name, engine.children[k].name);
}

TEST(Schema, ExtendingRefusesAModelSectionAndANameDeclaredTwice) {
  using namespace schema;
  const SchemaNode leaf = number("x", dim::kNone, 1.0, Rule::any(), "x");
  EXPECT_THROW(extended(engine_schema(), {section("extra", "a model section", {leaf})}),
               std::logic_error);
  EXPECT_THROW(extended(engine_schema(), {study(section("bond", "again", {leaf}))}),
               std::logic_error);
  const SchemaNode ok = extended(engine_schema(), {study(section("extra", "a study", {leaf}))});
  EXPECT_EQ(ok.children.size(), engine_schema().children.size() + 1);
}

TEST(Schema, AConfigLoadsAgainstTheSchemaOfTheLayerThatReadsIt) {
  const std::string yaml = "calibration:\n  driver: ceres\n";
  try {
    Config::from_yaml(yaml, "engine.yaml");
    FAIL() << "the engine's schema has no calibration section";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration"), std::string::npos) << e.what();
  }
  const Config c = Config::from_yaml(yaml, "aggfit.yaml", aggfit_schema());
  EXPECT_EQ(c.text("calibration.driver"), "ceres");
  EXPECT_EQ(&c.schema(), &aggfit_schema());
  EXPECT_EQ(&Config(c).schema(), &aggfit_schema()) << "a copy keeps its schema";
}

TEST(Schema, TheSimilarityTransformLeavesTheLayersSectionsAlone) {
  Config c(aggfit_schema());
  c.apply_override("import.reference_depth=100 nm");
  c.apply_override("synthetic.approach=30 nm");
  const Config k = similarity_scaled(c, 16.0);
  EXPECT_EQ(k.number("import.reference_depth"), 100e-9);
  EXPECT_EQ(k.number("synthetic.approach"), 30e-9);
  EXPECT_EQ(k.number("bond.radius"), 16.0 * c.number("bond.radius")) << "the model is scaled";
}

// Every config the repository ships loads against the full schema: a key renamed or removed in
// the schema, or a value out of its range, fails here, not in a researcher's first run.
TEST(Schema, EveryShippedConfigLoads) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(AGGFIT_SOURCE_DIR "/configs"))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u) << "the shipped configs were not found";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    EXPECT_NO_THROW(Config::from_file(f.string(), aggfit_schema()));
  }
}

// The resolved config's lines outside the study sections and `parallel`, each with its
// top-level section in front.
std::vector<std::string> model_lines(const Config& c) {
  std::set<std::string> skipped{"parallel"};
  for (const SchemaNode& s : c.schema().children)
    if (s.study) skipped.insert(s.name);
  std::vector<std::string> lines;
  std::istringstream yaml(c.to_yaml());
  std::string line, section;
  while (std::getline(yaml, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] != ' ') section = line.substr(0, line.find(':'));
    if (!skipped.count(section)) lines.push_back(section + " |" + line);
  }
  return lines;
}

// The studies of the paper aggregate run configs/paper.yaml's model: every model key the same
// but those the study varies (its sweep's or calibration's parameter paths). A study config
// does not inherit paper.yaml, so a key it leaves out falls back to the built-in default:
// Table 1's sweep made its bonds at the built-in 4 nm creation gap (bond coordination about
// 6.5, not MODEL.md §8's 8) until session 22.
TEST(Schema, ThePaperStudiesRunThePaperModel) {
  const std::string dir = AGGFIT_SOURCE_DIR "/configs/";
  const Config paper = Config::from_file(dir + "paper.yaml", aggfit_schema());
  const std::vector<std::string> expected = model_lines(paper);
  for (const char* name : {"table1-sweep.yaml", "table2-sweep.yaml", "paper-calibration.yaml"}) {
    SCOPED_TRACE(name);
    Config study = Config::from_file(dir + name, aggfit_schema());
    for (const std::string list : {"sweep.parameters", "calibration.parameters"}) {
      for (std::size_t k = 0; k < study.list_size(list); ++k) {
        const std::string path = study.text(list + "." + std::to_string(k) + ".path");
        study.set_number(path, paper.number(path));
      }
    }
    const std::vector<std::string> lines = model_lines(study);
    ASSERT_EQ(lines.size(), expected.size());
    for (std::size_t k = 0; k < lines.size(); ++k) EXPECT_EQ(lines[k], expected[k]);
  }
}

}  // namespace
}  // namespace aggfit::testing

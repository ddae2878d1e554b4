// Every ready config in configs/ loads: a stale key or value fails here, not in a user's hands.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/recordings/pointing_config.hpp"
#include "wristlab/recordings/torque_config.hpp"
#include "wristlab/recordings/variability_study.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;

std::string config(const std::string& name) { return std::string(WRISTLAB_SOURCE_DIR) + "/configs/" + name; }

TEST(ReadyConfigs, EveryConfigLoads) {
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(std::string(WRISTLAB_SOURCE_DIR) + "/configs")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(name);
    if (name == "chapter2-torques.toml") {
      EXPECT_NO_THROW(load_torque_study(entry.path().string()));
    } else if (name == "pointing-experiment.toml") {
      EXPECT_NO_THROW(load_pointing_study(entry.path().string()));
    } else if (name == "variability-pointing.toml") {
      EXPECT_NO_THROW(load_variability_study(entry.path().string()));
    } else {
      EXPECT_NO_THROW(load_study_config(entry.path().string()));
    }
    ++loaded;
  }
  // The configs listed in docs/study.md (stochastic-control among them), chapter2-torques, pointing-experiment and variability-pointing.
  EXPECT_EQ(loaded, 21);
}

TEST(ReadyConfigs, TheDefaultStudyIsTheThesisChapter3Setup) {
  const StudyConfig c = load_study_config(config("thesis-chapter3.toml"));
  EXPECT_EQ(c.targets.count, 72);
  EXPECT_EQ(c.targets.radius_deg, 15.0);
  EXPECT_EQ(c.hypotheses.size(), 7u);
  ASSERT_EQ(c.sweep.size(), 1u);
  EXPECT_EQ(c.sweep[0].parameters.K, mean_parameters().K);
  const StudyConfig kaa = load_study_config(config("sensitivity-kaa.toml"));
  EXPECT_EQ(kaa.sweep.size(), 7u);
}

// The written config of every ready config is a fixed point: reading it and writing it again
// gives the same text, so it holds every value the run used (a default it left out would be
// filled in again by the reader, but a value it wrote differently would show here).
TEST(ReadyConfigs, EveryWrittenConfigReadsBackToItself) {
  for (const auto& entry : fs::directory_iterator(std::string(WRISTLAB_SOURCE_DIR) + "/configs")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(name);
    std::string written, again;
    if (name == "chapter2-torques.toml") {
      written = load_torque_study(entry.path().string()).resolved_toml();
      again = parse_torque_study(written, "config.toml", "").resolved_toml();
    } else if (name == "pointing-experiment.toml") {
      written = load_pointing_study(entry.path().string()).resolved_toml();
      again = parse_pointing_study(written, "config.toml", "").resolved_toml();
    } else if (name == "variability-pointing.toml") {
      written = load_variability_study(entry.path().string()).resolved_toml();
      again = parse_variability_study(written, "config.toml", "").resolved_toml();
    } else {
      written = load_study_config(entry.path().string()).resolved_toml();
      again = parse_study_config(written, "config.toml", "").resolved_toml();
    }
    EXPECT_EQ(again, written);
  }
}

// The default study's written config names every option of every hypothesis it ran, and
// running it gives the same predictions, byte for byte.
TEST(ReadyConfigs, TheDefaultStudysWrittenConfigReproducesItsPredictions) {
  const StudyConfig original = load_study_config(config("thesis-chapter3.toml"));
  const std::string written = original.resolved_toml();
  const toml::table table = parse_toml(written, "config.toml");
  for (const HypothesisRun& h : original.hypotheses) {
    SCOPED_TRACE(h.name);
    const toml::table* options = table["hypotheses"][h.name].as_table();
    ASSERT_NE(options, nullptr);
    std::size_t keys = 0;
    for (const auto& kv : *options) (void)kv, ++keys;
    std::size_t declared = 0;
    for (const HypothesisInfo& i : registered_hypotheses())
      if (i.name == h.hypothesis_name) declared = i.option_rows().size();
    EXPECT_GT(declared, 0u);
    EXPECT_EQ(keys, declared);
  }
  const StudyConfig again = parse_study_config(written, "config.toml", "");
  StudyRunOptions o;
  o.threads = 2;
  EXPECT_EQ(predictions_csv(again, run_study(again, o)), predictions_csv(original, run_study(original, o)));
}

// [fit], [signal] and [recordings] are one struct each with one reader: a bad value gets the
// same message from every study that reads the table.
TEST(ReadyConfigs, SharedTablesGetTheSameMessageFromEveryStudy) {
  test::TempDir dir;
  const auto message = [&](const std::string& text, int kind) {
    const std::string path = dir.write("c.toml", text);
    try {
      if (kind == 0) load_study_config(path);
      if (kind == 1) load_torque_study(path);
      if (kind == 2) load_pointing_study(path);
    } catch (const InputError& e) {
      const std::string m = e.what();
      return m.substr(m.find(": key") + 2);  // the key's message, without the file position
    }
    return std::string("(no error)");
  };
  const std::string run = "study = \"s\"\n[hypotheses]\nrun = [\"work\"]\n";
  const std::string torques = "study = \"s\"\n[synthetic]\n[[subjects]]\nname = \"A\"\n";
  const std::string pointing = "study = \"s\"\n[synthetic]\n[spread]\ncount = 1\n";
  const std::string fit = "[fit]\nmin_frequency_cycles_per_rev = 1000\n";
  EXPECT_EQ(message(run + fit, 0), message(pointing + fit, 2));
  EXPECT_EQ(message(run + fit, 0), "key 'fit.min_frequency_cycles_per_rev' must be a number in [1e-06, 100]");
  for (const std::string table : {"[signal]\ncutoff_hz = 1e9\n", "[recordings]\nmax_gap_factor = 1\n",
                                  "[recordings]\ncalibration_s = 1e5\n"}) {
    SCOPED_TRACE(table);
    EXPECT_EQ(message(torques + table, 1), message(pointing + table, 2));
    EXPECT_NE(message(torques + table, 1), "(no error)");
  }
}

TEST(ReadyConfigs, EarlierSpellingsAreRefusedWithTheNewOnes) {
  test::TempDir dir;
  const auto message = [&](const std::string& text, bool torques) {
    const std::string path = dir.write("c.toml", text);
    try {
      if (torques) load_torque_study(path);
      else load_study_config(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string run = "[hypotheses]\nrun = [\"work\"]\n";
  EXPECT_NE(message("study = \"s\"\noutput = \"x\"\n" + run, false).find("write [output] folder = \"x\""),
            std::string::npos);
  EXPECT_NE(message("[study]\nname = \"s\"\n", true).find("write study = \"<name>\""), std::string::npos);
  EXPECT_NE(message("study = \"s\"\n[protocol]\n", true).find("the table [synthetic]"), std::string::npos);
  EXPECT_NE(message("study = \"s\"\n" + run + "[sweep]\nkind = \"monte-carlo\"\n", false)
                .find("'monte-carlo' is spelled 'monte_carlo'"),
            std::string::npos);
}

}  // namespace
}  // namespace wristlab

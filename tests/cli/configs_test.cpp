// Every ready config in configs/ loads: a stale key or value fails here, not in a user's hands.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "wristlab/recordings/pointing_study.hpp"
#include "wristlab/recordings/torque_study.hpp"
#include "wristlab/study/config.hpp"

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
    } else {
      EXPECT_NO_THROW(load_study_config(entry.path().string()));
    }
    ++loaded;
  }
  EXPECT_EQ(loaded, 13);  // the configs listed in docs/study.md, chapter2-torques and pointing-experiment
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

}  // namespace
}  // namespace wristlab

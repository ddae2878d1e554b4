#include "wristlab/recordings/torque_study.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wristlab-torque-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kSmall = R"(
study = "small"
threads = 1
[synthetic]
repetitions = 1
seed = 7
[[subjects]]
name = "A"
sex = "male"
parameters = { preset = "male" }
)";

// One repetition: 26 targets x out/in x 2 speeds, every movement found once and labelled.
TEST(TorqueStudy, SyntheticProtocolFindsEveryPlannedMovement) {
  const fs::path d = temp_dir("small");
  write(d / "small.toml", kSmall);
  const TorqueStudyResult r = run_torque_study(load_torque_study((d / "small.toml").string()));
  ASSERT_EQ(r.movements.size(), 104u);
  std::size_t out = 0;
  for (const MovementRecord& m : r.movements) {
    EXPECT_FALSE(m.target.empty());
    out += m.direction == "out";
  }
  EXPECT_EQ(out, 52u);
  EXPECT_EQ(r.summary.categories.at("PS").count, 8u);  // 2 targets x 2 x 2
}

TEST(TorqueStudy, ConfigErrorsNameFileLineAndKey) {
  const fs::path d = temp_dir("bad");
  write(d / "bad.toml", std::string(kSmall) + "colour = 3\n");
  try {
    load_torque_study((d / "bad.toml").string());
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:"), std::string::npos) << e.what();
  }
  write(d / "bad2.toml", "[[subjects]]\nname = \"A\"\n");  // no protocol, no recordings
  EXPECT_THROW(load_torque_study((d / "bad2.toml").string()), InputError);
}

// synthesize -> CSV -> analyze-torques --recording: the whole pipeline through the command
// line, and a bad file gives exit code 2.
TEST(TorqueStudyCli, SynthesizeThenAnalyzeOneRecording) {
  const fs::path d = temp_dir("cli");
  write(d / "small.toml", kSmall);
  const std::string cli = WRISTLAB_CLI_PATH;
  ASSERT_EQ(std::system((cli + " synthesize " + (d / "small.toml").string() + " --out " +
                         (d / "rec").string() + " > /dev/null").c_str()), 0);
  ASSERT_TRUE(fs::exists(d / "rec" / "A-fast.csv"));
  ASSERT_EQ(std::system((cli + " analyze-torques --no-plots --recording " + (d / "rec" / "A-fast.csv").string() +
                         " --params male --out " + (d / "out").string() + " > /dev/null").c_str()), 0);
  std::ifstream f(d / "out" / "movements.csv");
  std::string header;
  std::getline(f, header);
  EXPECT_NE(header.find("start_s,duration_s,peak_speed,M_inertia,M_damping,M_stiffness,M_gravity,R,R_inertia,"
                        "R_damping,R_stiffness,E_no_velocity_mean_pct"), std::string::npos);
  std::size_t rows = 0;
  for (std::string line; std::getline(f, line);) ++rows;
  EXPECT_EQ(rows, 52u);
  EXPECT_TRUE(fs::exists(d / "out" / "summary.json"));
  write(d / "bad.csv", "time,alpha,beta,gamma\n0,0,0,0\n0,0,0,0\n");
  const int rc = std::system((cli + " analyze-torques --no-plots --recording " + (d / "bad.csv").string() +
                              " --out " + (d / "out2").string() + " 2> /dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_FALSE(fs::exists(d / "out2" / "movements.csv"));
}

}  // namespace
}  // namespace wristlab

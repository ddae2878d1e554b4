#pragma once
// A scratch folder per test for study configs: write files, load a config, read its error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "wristlab/common/error.hpp"
#include "wristlab/study/config.hpp"

namespace wristlab::test {

class StudyConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("wristlab_study_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  StudyConfig load(const std::string& text) { return load_study_config(write("cfg.toml", text)); }
  // The InputError message of loading `text` as cfg.toml ("(no error)" if it loads), with the
  // folder stripped so that expectations read "cfg.toml:line:col: ...".
  std::string error_of(const std::string& text) {
    try {
      load(text);
    } catch (const InputError& e) {
      const std::string m = e.what();
      const std::string prefix = (dir_ / "").string();
      return m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m;
    }
    return "(no error)";
  }
  std::filesystem::path dir_;
};

}  // namespace wristlab::test

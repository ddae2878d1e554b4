#pragma once
// Shared helpers of the test suite: temporary folders, running commands, reading files.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <memory>
#include <vector>

#include "wristlab/numerics/nlp.hpp"
#include "wristlab/study/hypothesis.hpp"

namespace wristlab::test {

/// True in the sanitizer build (GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address). That
/// build is there for memory errors and undefined behaviour along every code path; the
/// convergence sweeps over many targets, about ten times slower instrumented, run in full in the
/// Release build and on a few of their targets in this one.
#ifdef __SANITIZE_ADDRESS__
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif

/// A fresh temporary folder, removed when the object goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` in the folder; returns the full path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

/// What a command printed and returned.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs a shell command line with optional standard input.
CommandResult run_command(const std::string& command, const std::string& stdin_text = "");
/// Runs the wristlab CLI with `args` (a shell-quoted string), optional standard input.
CommandResult run_cli(const std::string& args, const std::string& stdin_text = "");

std::string read_text(const std::string& path);

/// A hypothesis from an inline TOML options table ("inline.toml"), as a study config would give
/// them (strict: an unknown key is an InputError).
std::unique_ptr<Hypothesis> make_hypothesis_with(const std::string& name, const std::string& toml_text);

/// `hypothesis`'s Delta-PS at `targets`, the even-indexed ones on one thread and the odd on a
/// second, at once (for the tests that a prediction does not depend on the thread it runs on).
std::vector<double> delta_ps_on_two_threads(const Hypothesis& hypothesis, const Parameters& p,
                                            const std::vector<Target>& targets);

/// A bad option of a hypothesis and a piece of the error it must give.
struct RefusedOption {
  const char* hypothesis;
  const char* toml;
  const char* expected;
};
/// Expects make_hypothesis_with() to throw InputError containing `expected` for each case.
void expect_options_refused(const std::vector<RefusedOption>& cases);

/// The hypotheses of hypotheses/ (the test suite registers test-only ones besides).
std::vector<std::string> project_hypotheses();

/// Angles in the wrist's range used by sampled tests: PS +-90 deg, FE and RUD +-40 deg.
Eigen::Vector3d random_posture(unsigned seed);
Eigen::Vector3d random_velocity(unsigned seed, double scale = 3.0);

/// min (x - 1)^2 + (y - 2)^2 + (z + 1)^2  s.t.  x + y + z = 1 (a projection onto a plane), the
/// NLP of the dense solvers' tests (tests/numerics/), with analytic gradients or none.
NlpProblem equality_problem(bool analytic);

}  // namespace wristlab::test

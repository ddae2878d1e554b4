#include "wristlab/hypotheses/builtin.hpp"
#include "test_support.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"

namespace wristlab::test {
namespace {

// The test program names the project's hypotheses in configs, like the command line: they are
// registered before any test runs (the tests' own ones register beside them).
const bool kBuiltinHypotheses = (register_builtin_hypotheses(), true);

}  // namespace


TempDir::TempDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          ("wristlab-test-" + std::to_string(rd()) + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  const std::string p = file(name);
  std::filesystem::create_directories(std::filesystem::path(p).parent_path());
  std::ofstream(p) << text;
  return p;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

CommandResult run_command(const std::string& command, const std::string& stdin_text) {
  TempDir dir;
  const std::string in = dir.write("stdin.txt", stdin_text);
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = command + " < '" + in + "' > '" + out + "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

CommandResult run_cli(const std::string& args, const std::string& stdin_text) {
  return run_command(std::string("'") + WRISTLAB_CLI_PATH + "' " + args, stdin_text);
}

std::unique_ptr<Hypothesis> make_hypothesis_with(const std::string& name, const std::string& toml_text) {
  static thread_local toml::table table;  // kept alive while the hypothesis reads it
  table = toml::parse(toml_text, std::string_view("inline.toml"));
  TomlOptions o(&table, "inline.toml", "hypotheses." + name);
  return make_hypothesis(name, o);
}

std::vector<double> delta_ps_on_two_threads(const Hypothesis& h, const Parameters& p, const std::vector<Target>& targets) {
  std::vector<double> out(targets.size());
  const auto share = [&](std::size_t first) {
    for (std::size_t i = first; i < targets.size(); i += 2) out[i] = h.predict(p, targets[i]).delta_ps;
  };
  std::thread a(share, 0), b(share, 1);
  a.join();
  b.join();
  return out;
}

void expect_options_refused(const std::vector<RefusedOption>& cases) {
  for (const RefusedOption& c : cases) {
    try {
      make_hypothesis_with(c.hypothesis, c.toml);
      ADD_FAILURE() << c.hypothesis << ": no error for " << c.toml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

std::vector<std::string> project_hypotheses() {
  return {"coupled_interaction", "effort", "interaction", "path_length",
          "postural_effort", "potential_energy", "work"};
}

Eigen::Vector3d random_posture(unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> ps(-90 * kDeg, 90 * kDeg), w(-40 * kDeg, 40 * kDeg);
  const double a = ps(gen), b = w(gen), g = w(gen);
  return {a, b, g};
}

Eigen::Vector3d random_velocity(unsigned seed, double scale) {
  std::mt19937 gen(seed * 7919u + 13u);
  std::uniform_real_distribution<double> u(-scale, scale);
  const double a = u(gen), b = u(gen), g = u(gen);
  return {a, b, g};
}

NlpProblem equality_problem(bool analytic) {
  NlpProblem p;
  p.lower = NlpVector::Constant(3, -10.0);
  p.upper = NlpVector::Constant(3, 10.0);
  p.objective.value = [](const NlpVector& x) {
    return (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2) + (x[2] + 1) * (x[2] + 1);
  };
  NlpFunction h;
  h.value = [](const NlpVector& x) { return x[0] + x[1] + x[2] - 1.0; };
  if (analytic) {
    p.objective.gradient = [](const NlpVector& x, NlpVector& g) {
      g.resize(3);
      g << 2 * (x[0] - 1), 2 * (x[1] - 2), 2 * (x[2] + 1);
    };
    h.gradient = [](const NlpVector&, NlpVector& g) { g = NlpVector::Ones(3); };
  }
  p.equalities.push_back(h);
  return p;
}

}  // namespace wristlab::test

// wristlab synthesize: writes the synthetic protocol's recordings of a study config.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "wristlab/recordings/torque_study.hpp"

namespace wristlab::cli {
namespace {

struct Options {
  std::string config;
  std::string out;
};

void run(const Options& o) {
  const TorqueStudyConfig c = load_torque_study(o.config);
  const std::string dir =
      o.out.empty() ? (std::filesystem::path("results") / c.header.name / "recordings").string() : o.out;
  const auto written = write_synthetic_recordings(c, dir);
  std::cout << "synthesize: " << written.size() << " recordings (" << spelling(c.synthetic_format) << ") -> "
            << dir << "\n";
}

}  // namespace

void add_synthesize_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "synthesize", "Writes the synthetic protocol's recordings (26 star targets, Section 2.2.1) of a config");
  sub->add_option("CONFIG", o->config, "study config with a [protocol] table")->required();
  sub->add_option("--out", o->out, "output folder (default results/<study>/recordings)");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

// wristlab analyze-torques: the Chapter 2 torque analysis of a study config or one recording.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "mapping_option.hpp"
#include "plots.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/recordings/torque_report.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace analyze_torques_command {

struct Options {
  std::string config;
  std::string recording;
  std::string params = "mean";
  bool degrees = false;
  MappingFlags mapping;
  std::string out;
  bool plots = true;
};

void run(const Options& o) {
  TorqueStudyConfig c;
  if (!o.config.empty()) {
    if (!o.recording.empty()) throw InputError("give either CONFIG or --recording, not both");
    c = load_torque_study(o.config);
  } else {
    if (o.recording.empty()) throw InputError("analyze-torques needs CONFIG or --recording FILE");
    if (o.out.empty()) throw InputError("--recording needs --out DIR");
    RecordingOptions ro;
    ro.angle_unit = o.degrees ? AngleUnit::kDegrees : AngleUnit::kRadians;
    c = torque_study_of_recording(o.recording, o.params, ro);
  }
  // Flags given replace the config's [recordings] values.
  if (any_mapping_flag(o.mapping)) apply_mapping_flags(o.mapping, c.recording);
  if (!o.out.empty()) c.output_dir = o.out;
  const std::string& dir = c.output_dir;
  const TorqueStudyResult r = run_torque_study(c);
  write_torque_study(c, r, dir);
  std::cout << "analyze-torques: " << r.movements.size() << " movements of " << c.subjects.size()
            << " subject(s) in " << r.analysis_seconds << " s on " << r.threads << " thread(s) ("
            << (c.synthetic ? "synthesis" : "reading") << ": " << r.input_seconds
            << " s of worker time) -> " << dir << "\n";
  if (o.plots) draw_plots("plot_torques.py", {dir}, "analyze-torques");
}

}  // namespace analyze_torques_command

void add_analyze_torques_command(CLI::App& app) {
  using namespace analyze_torques_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "analyze-torques",
      "Chapter 2 torque analysis: per-element torques (Eq. 2-3), interaction ratios (Eq. 2-4, "
      "2-5) and approximation errors of recorded or synthetic movements");
  sub->add_option("CONFIG", o->config, "study config (TOML), e.g. configs/chapter2-torques.toml");
  sub->add_option("--recording", o->recording,
                  "one recording (CSV: time,alpha,beta,gamma or two-sensor orientations; OpenSim "
                  ".sto/.mot; MATLAB .mat) instead of a config");
  sub->add_option("--params", o->params, "with --recording: male | female | mean | FILE.toml")
      ->capture_default_str();
  sub->add_flag("--degrees", o->degrees, "with --recording: angle columns without unit are degrees (CSV)");
  add_mapping_flags(sub, o->mapping, true);
  sub->add_option("--out", o->out, "output folder (default results/<study>)");
  sub->add_flag("!--no-plots", o->plots, "do not run scripts/plot_torques.py");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

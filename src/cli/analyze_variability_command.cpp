// wristlab analyze-variability: the uncontrolled-manifold analysis of repeated movements.
#include <iostream>

#include "commands.hpp"
#include "plots.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/recordings/variability_study.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace analyze_variability_command {

struct Options {
  std::string config;
  std::string out;
  bool plots = true;
};

void run(const Options& o) {
  VariabilityStudyConfig c = load_variability_study(o.config);
  if (!o.out.empty()) c.output_dir = o.out;
  const VariabilityStudyResult r = run_variability_study(c);  // every check before anything is written
  write_variability_study(c, r, c.output_dir);
  const UcmValues pooled = ucm_values(r.analysis.pooled.end);
  std::cout << "analyze-variability: " << r.trials.sets.size() << " targets, " << r.source_note
            << "; pooled dV at the end " << pooled.dv << " [" << r.analysis.pooled.dv_end_ci.low << ", "
            << r.analysis.pooled.dv_end_ci.high << "], dVz " << pooled.dvz << " (" << r.seconds << " s) -> "
            << c.output_dir << "\n";
  if (o.plots) draw_plots("plot_variability.py", {c.output_dir}, "analyze-variability");
}

}  // namespace analyze_variability_command

void add_analyze_variability_command(CLI::App& app) {
  using namespace analyze_variability_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "analyze-variability",
      "uncontrolled-manifold analysis (Scholz & Schoner 1999) of repeated movements per target: recorded "
      "trials (CSV, .sto/.mot list) or the pointing experiment's movements with motor noise");
  sub->add_option("CONFIG", o->config, "config (TOML), e.g. configs/variability-trials.toml")->required();
  sub->add_option("--out", o->out, "output folder (default: the config's, results/<study>)");
  sub->add_flag("!--no-plots", o->plots, "do not run scripts/plot_variability.py");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

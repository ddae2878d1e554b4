// wristlab analyze-pointing: the pointing-experiment analysis of Section 3.2.1.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "mapping_option.hpp"
#include "plots.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/recordings/pointing_report.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace analyze_pointing_command {

struct Options {
  std::string config;
  std::string out;
  bool plots = true;
  MappingFlags mapping;
};

void run(const Options& o) {
  PointingStudyConfig c = load_pointing_study(o.config);
  // Flags given replace the config's [recordings] values.
  if (any_mapping_flag(o.mapping)) apply_mapping_flags(o.mapping, c.recording);
  if (!o.out.empty()) c.output_dir = o.out;
  const PointingStudyResult r = run_pointing_study(c);
  write_pointing_study(c, r, c.output_dir);
  std::size_t matched = 0;
  for (const ClosedLoopCheck& k : r.closed_loop) matched += k.amplitude_ok && k.frequency_ok && k.phase_ok;
  std::cout << "analyze-pointing: " << r.analysis.movements.size() << " outbound movements of "
            << c.subjects.size() << " subject(s); analysis " << r.analysis_seconds << " s";
  if (c.synthetic)
    std::cout << " (synthesis " << r.synthesis_seconds << " s; closed loop " << matched << "/"
              << r.closed_loop.size() << " subjects within allowance)";
  std::cout << " -> " << c.output_dir << "\n";
  if (o.plots) draw_plots("plot_pointing.py", {c.output_dir}, "analyze-pointing");
}

}  // namespace analyze_pointing_command

void add_analyze_pointing_command(CLI::App& app) {
  using namespace analyze_pointing_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "analyze-pointing",
      "Section 3.2.1 pointing analysis: Delta-PS per outbound movement, drift-corrected target "
      "angle (Figure 3-2), subject sine fits (Table 3-1), radius and speed tests");
  sub->add_option("CONFIG", o->config, "study config (TOML), e.g. configs/pointing-experiment.toml")->required();
  sub->add_option("--out", o->out, "output folder (default: the config's, results/<study>)");
  sub->add_flag("!--no-plots", o->plots, "do not run scripts/plot_pointing.py");
  add_mapping_flags(sub, o->mapping, true);
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

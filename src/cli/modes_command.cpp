// wristlab modes: the linearised modes of the wrist at a rest posture (docs/tremor.md).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "rest_options.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/model/modes.hpp"
#include "wristlab/model/static_stability.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace modes_command {

struct Options {
  RestOptions rest;
  std::string output;
};

void run(const Options& o) {
  const Parameters p = resolve_parameters(o.rest.params);
  const Eigen::Vector3d q0 = o.rest.posture();
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const ModalAnalysis a = modal_analysis(lin);
  const StaticStability stability = static_stability(lin);

  std::ostringstream csv;
  csv << "mode,natural_frequency_hz,damping_ratio,damped_frequency_hz,undamped_frequency_hz,"
         "shape_alpha,shape_beta,shape_gamma,kind\n";
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    const Mode& m = a.modes[i];
    csv << i + 1 << ',' << format_double(m.natural_frequency_hz) << ',' << format_double(m.damping_ratio)
        << ',' << format_double(m.damped_frequency_hz) << ',' << format_double(m.undamped_frequency_hz);
    for (int j = 0; j < 3; ++j) csv << ',' << format_double(m.shape[j]);
    csv << ',' << to_string(m.kind) << '\n';
  }
  if (!o.output.empty()) write_file_atomically(o.output, [&](std::ostream& f) { f << csv.str(); });

  std::printf("modes of the wrist at rest at (%.1f, %.1f, %.1f) deg, parameters %s\n", o.rest.posture_deg[0],
              o.rest.posture_deg[1], o.rest.posture_deg[2], o.rest.params.c_str());
  std::printf("%-4s %-12s %10s %8s %10s %10s   %s\n", "mode", "kind", "f_n [Hz]", "zeta", "f_d [Hz]",
              "f_u [Hz]", "shape (alpha, beta, gamma), M-normalised [1/sqrt(kg m^2)]");
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    const Mode& m = a.modes[i];
    std::printf("%-4zu %-12s %10.4f %8.4f %10.4f %10.4f   (%.3f, %.3f, %.3f)\n", i + 1,
                std::string(to_string(m.kind)).c_str(), m.natural_frequency_hz, m.damping_ratio,
                m.damped_frequency_hz, m.undamped_frequency_hz, m.shape[0], m.shape[1], m.shape[2]);
  }
  std::printf("eigen-solution residuals: damped %.1e, undamped %.1e\n", a.damped_residual, a.undamped_residual);
  std::printf("static margin: %s\n", describe_static_stability(stability).c_str());
}

}  // namespace modes_command

void add_modes_command(CLI::App& app) {
  using namespace modes_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "modes",
      "Modes of the model linearised at a rest posture: natural and damped frequencies, damping "
      "ratios, undamped mode shapes (M x'' + B x' + (K + dg/dq) x = u)");
  o->rest.add_to(sub);
  sub->add_option("--output", o->output, "CSV of the modes (columns in docs/tremor.md)");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

#pragma once
// Sub-commands of the wristlab command line. Each adds itself to the app; its callback throws
// InputError for bad input, which main() turns into one line on stderr and exit code 2.

#include <CLI/CLI.hpp>
#include <string>

namespace wristlab::cli {

void add_inverse_dynamics_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_analyze_torques_command(CLI::App& app);
void add_synthesize_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_hypotheses_command(CLI::App& app);
void add_options_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_analyze_pointing_command(CLI::App& app);
void add_modes_command(CLI::App& app);
void add_frequency_response_command(CLI::App& app);
void add_tremor_command(CLI::App& app);
void add_analyze_variability_command(CLI::App& app);

/// `wristlab --version`: the version, then the version of each library the results depend on.
std::string version_text();

}  // namespace wristlab::cli

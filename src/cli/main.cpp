// wristlab: the command line. Parsing, printing and exit codes only; the physics is in the library.
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/hypotheses/builtin.hpp"

int main(int argc, char** argv) {
  wristlab::register_builtin_hypotheses();
  CLI::App app{"wristlab: dynamics and control of wrist and forearm movements (Peaden 2013)"};
  app.set_version_flag("--version", wristlab::cli::version_text());
  app.require_subcommand(1);
  wristlab::cli::add_inverse_dynamics_command(app);
  wristlab::cli::add_simulate_command(app);
  wristlab::cli::add_analyze_torques_command(app);
  wristlab::cli::add_synthesize_command(app);
  wristlab::cli::add_run_command(app);
  wristlab::cli::add_hypotheses_command(app);
  wristlab::cli::add_options_command(app);
  wristlab::cli::add_merge_command(app);
  wristlab::cli::add_analyze_pointing_command(app);
  wristlab::cli::add_analyze_variability_command(app);
  wristlab::cli::add_modes_command(app);
  wristlab::cli::add_frequency_response_command(app);
  wristlab::cli::add_tremor_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "wristlab: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const wristlab::InputError& e) {
    std::cerr << "wristlab: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "wristlab: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

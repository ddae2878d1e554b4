// wristlab frequency-response: tremor propagation, from a sinusoidal torque at each joint to
// each joint's angle and to the pointing direction (docs/tremor.md).
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "plots.hpp"
#include "rest_options.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/model/frequency_response.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace frequency_response_command {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Options {
  RestOptions rest;
  UnstableRestOption unstable;
  double from_hz = 0.5;
  double to_hz = 20.0;
  int points = 200;
  std::string output;
  std::string plot;
};

// arg() in (-180, 180] degrees.
double phase_deg(std::complex<double> h) {
  const double d = std::arg(h) * kRadToDeg;
  return d <= -180.0 ? d + 360.0 : d;
}

void run(const Options& o) {
  const Parameters p = resolve_parameters(o.rest.params);
  const Eigen::Vector3d q0 = o.rest.posture();
  std::vector<double> f;
  try {
    f = log_spaced_frequencies(o.from_hz, o.to_hz, o.points);
  } catch (const InputError& e) {
    throw InputError(std::string("--from-hz, --to-hz, --points: ") + e.what());
  }
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const StaticStability stability = o.unstable.check(lin, "a frequency response");
  const std::vector<FrequencyResponsePoint> response = frequency_response(lin, f);

  const char* joints[3] = {"alpha", "beta", "gamma"};
  std::ostringstream csv;
  // An unstable rest has no steady response: the table says so in a comment line, which the
  // project's CSV reader and the plot script skip.
  if (!stability.stable()) csv << "# " << unstable_rest_mark(stability) << "; not a steady-state response\n";
  csv << "frequency_hz,input,output,magnitude_deg_per_nm,phase_deg\n";
  for (const FrequencyResponsePoint& r : response)
    for (int in = 0; in < 3; ++in) {
      for (int out = 0; out < 3; ++out)
        csv << format_double(r.frequency_hz) << ',' << joints[in] << ',' << joints[out] << ','
            << format_double(std::abs(r.joint(out, in)) * kRadToDeg) << ','
            << format_double(phase_deg(r.joint(out, in))) << '\n';
      csv << format_double(r.frequency_hz) << ',' << joints[in] << ",pointing,"
          << format_double(r.pointing[in] * kRadToDeg) << ",\n";
    }
  // Without --output the CSV goes to standard output, unless a plot is asked for: the plot is
  // drawn from a CSV next to it.
  const bool to_stdout = o.output.empty() && o.plot.empty();
  const std::string csv_path = o.output.empty() ? o.plot + ".csv" : o.output;
  if (to_stdout) std::cout << csv.str() << std::flush;
  else write_file_atomically(csv_path, [&](std::ostream& s) { s << csv.str(); });

  // The peaks of the pointing direction's response per input, for the reader.
  if (!stability.stable()) std::cerr << unstable_rest_mark(stability) << "; not a steady-state response\n";
  std::cerr << "frequency response at (" << o.rest.posture_deg[0] << ", " << o.rest.posture_deg[1] << ", "
            << o.rest.posture_deg[2] << ") deg, " << f.size() << " frequencies from " << o.from_hz << " to "
            << o.to_hz << " Hz\n";
  for (int in = 0; in < 3; ++in) {
    std::size_t best = 0;
    for (std::size_t k = 0; k < response.size(); ++k)
      if (response[k].pointing[in] > response[best].pointing[in]) best = k;
    std::cerr << "  torque at " << joints[in] << ": pointing excursion peaks at "
              << response[best].frequency_hz << " Hz, " << response[best].pointing[in] * kRadToDeg
              << " deg per N m\n";
  }
  if (!o.plot.empty()) {
    draw_plots("plot_frequency_response.py", {csv_path, o.plot}, "frequency-response");
    if (o.output.empty()) std::remove(csv_path.c_str());
  }
}

}  // namespace frequency_response_command

void add_frequency_response_command(CLI::App& app) {
  using namespace frequency_response_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "frequency-response",
      "Frequency response of the model linearised at rest, H = (Kt - w^2 M + i w B)^-1, from a "
      "sinusoidal torque at each joint to each joint's angle and to the pointing direction");
  o->rest.add_to(sub);
  o->unstable.add_to(sub);
  sub->add_option("--from-hz", o->from_hz, "lowest frequency [Hz]")->capture_default_str();
  sub->add_option("--to-hz", o->to_hz, "highest frequency [Hz]")->capture_default_str();
  sub->add_option("--points", o->points, "frequencies, log-spaced")->capture_default_str();
  sub->add_option("--output", o->output,
                  "CSV: frequency_hz,input,output,magnitude_deg_per_nm,phase_deg (default: standard output)");
  sub->add_option("--plot", o->plot, "Bode plot (PNG), one panel pair per input");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

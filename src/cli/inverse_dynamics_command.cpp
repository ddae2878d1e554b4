// wristlab inverse-dynamics: per-component torques of joint-space states read from CSV.
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/model/dynamics.hpp"

namespace wristlab::cli {
namespace {

struct Options {
  std::string params = "mean";
  std::string approximation = "full";
  std::string input = "-";
  std::string output = "-";
};

const char* kStateColumns[9] = {"alpha",     "beta",     "gamma",     "alpha_dot", "beta_dot",
                                "gamma_dot", "alpha_ddot", "beta_ddot", "gamma_ddot"};
const char* kComponents[6] = {"acceleration", "velocity_product", "damping",
                              "stiffness",    "gravity",          "total"};

void run(const Options& o) {
  const Parameters p = resolve_parameters(o.params);
  const Approximation approx = approximation_from_string(o.approximation);
  const CsvTable table = read_csv_file(o.input);
  std::size_t col[9];
  for (int i = 0; i < 9; ++i) col[i] = table.column(kStateColumns[i]);
  if (table.rows.empty()) throw InputError(table.source + ": no data rows");

  // Everything is computed into memory first: bad input leaves no partial output.
  std::ostringstream out;
  for (std::size_t c = 0; c < table.header.size(); ++c) out << (c ? "," : "") << table.header[c];
  for (const char* comp : kComponents)
    for (const char* j : {"alpha", "beta", "gamma"}) out << ',' << comp << '_' << j;
  out << '\n';
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    double v[9];
    for (int i = 0; i < 9; ++i) v[i] = table.number(r, col[i]);
    const Eigen::Vector3d q(v[0], v[1], v[2]), qd(v[3], v[4], v[5]), qdd(v[6], v[7], v[8]);
    const TorqueComponents t = inverse_dynamics(p, q, qd, qdd, approx);
    for (std::size_t c = 0; c < table.rows[r].size(); ++c) out << (c ? "," : "") << table.rows[r][c];
    for (const Eigen::Vector3d* comp : {&t.acceleration, &t.velocity_product, &t.damping,
                                        &t.stiffness, &t.gravity, &t.total})
      for (int j = 0; j < 3; ++j) out << ',' << format_double((*comp)[j]);
    out << '\n';
  }
  if (o.output == "-") {
    std::cout << out.str() << std::flush;
  } else {
    write_file_atomically(o.output, [&](std::ostream& f) { f << out.str(); });
  }
}

}  // namespace

void add_inverse_dynamics_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "inverse-dynamics",
      "Per-component joint torques (Eq. 2-2) of states read from CSV with columns alpha, beta, "
      "gamma, *_dot, *_ddot [rad, rad/s, rad/s^2]");
  sub->add_option("--params", o->params, "male | female | mean | FILE.toml")->capture_default_str();
  sub->add_option("--approximation", o->approximation,
                  "full | no-velocity | linearized | decoupled (Section 2.3.3)")
      ->capture_default_str();
  sub->add_option("--input", o->input, "input CSV; - for standard input")->capture_default_str();
  sub->add_option("--output", o->output, "output CSV; - for standard output")->capture_default_str();
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

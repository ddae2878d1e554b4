// wristlab inverse-dynamics: per-component torques of joint-space states read from CSV or an
// OpenSim Storage file.
#include "commands.hpp"
#include "mapping_option.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/table_file.hpp"
#include "wristlab/model/dynamics.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace inverse_dynamics_command {

struct Options {
  std::string params = "mean";
  std::string approximation = "full";
  std::string input = "-";
  std::string output = "-";
  MappingFlags mapping;
};

const char* kStateColumns[9] = {"alpha",     "beta",     "gamma",     "alpha_dot", "beta_dot",
                                "gamma_dot", "alpha_ddot", "beta_ddot", "gamma_ddot"};
const char* kComponents[6] = {"acceleration", "velocity_product", "damping",
                              "stiffness",    "gravity",          "total"};

void run(const Options& o) {
  const Parameters p = resolve_parameters(o.params);
  const Approximation approx = approximation_from_string(o.approximation);
  TableReadOptions read;
  read.mapping = mapping_from_flags(o.mapping);
  const CsvTable table = read_table_file(o.input, read);
  std::size_t col[9];
  for (int i = 0; i < 9; ++i) col[i] = table.column(kStateColumns[i]);
  if (table.rows.empty()) throw InputError(table.source + ": no data rows");

  // Everything is computed into memory first: bad input leaves no partial output.
  CsvTable out;
  out.header = table.header;
  for (const char* comp : kComponents)
    for (const char* j : {"alpha", "beta", "gamma"}) out.header.push_back(std::string(comp) + '_' + j);
  const DynamicsModel model(p);
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    double v[9];
    for (int i = 0; i < 9; ++i) v[i] = table.number(r, col[i]);
    const Eigen::Vector3d q(v[0], v[1], v[2]), qd(v[3], v[4], v[5]), qdd(v[6], v[7], v[8]);
    const TorqueComponents t = inverse_dynamics(model, q, qd, qdd, approx);
    std::vector<std::string> row = table.rows[r];
    for (const Eigen::Vector3d* comp : {&t.acceleration, &t.velocity_product, &t.damping,
                                        &t.stiffness, &t.gravity, &t.total})
      for (int j = 0; j < 3; ++j) row.push_back(format_double((*comp)[j]));
    out.rows.push_back(std::move(row));
  }
  write_table_file(o.output, out, "wristlab inverse-dynamics");
}

}  // namespace inverse_dynamics_command

void add_inverse_dynamics_command(CLI::App& app) {
  using namespace inverse_dynamics_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "inverse-dynamics",
      "Per-component joint torques (Eq. 2-2) of states read from CSV or .sto/.mot with columns "
      "alpha, beta, gamma, *_dot, *_ddot [rad, rad/s, rad/s^2]");
  sub->add_option("--params", o->params, "male | female | mean | FILE.toml")->capture_default_str();
  sub->add_option("--approximation", o->approximation,
                  "full | no-velocity | linearized | decoupled (Section 2.3.3)")
      ->capture_default_str();
  sub->add_option("--input", o->input, "input CSV, OpenSim .sto/.mot or MATLAB .mat; - for standard input (CSV)")
      ->capture_default_str();
  sub->add_option("--output", o->output,
                  "output CSV, .sto (radians) / .mot (degrees) or .mat (MATLAB v5); - for standard output (CSV)")
      ->capture_default_str();
  add_mapping_flags(sub, o->mapping, false);
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

// wristlab simulate: forward simulation of a planned minimum-jerk movement's inverse-dynamics
// torques, or of a torque file, written as a time series (CSV or OpenSim Storage).
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "mapping_option.hpp"
#include "posture_option.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/table_file.hpp"
#include "wristlab/model/movement_simulation.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace simulate_command {

struct Options {
  std::string params = "mean";
  std::vector<double> start_deg{0.0, 0.0, 0.0};
  std::vector<double> end_deg;
  double duration = 0.5;
  double settle = 1.0;
  std::string torque_file;
  double dt = 1e-3;
  double rtol = 1e-8;
  double atol = 1e-10;
  std::string output = "-";
  MappingFlags mapping;
};

// The torque series of a table (CSV, .sto, .mot) with time,tau_alpha,tau_beta,tau_gamma.
TorqueSeries read_torques(const std::string& path, const MappingFlags& mapping) {
  TableReadOptions read;
  read.mapping = mapping_from_flags(mapping);
  read.quantity = MappedQuantity::kTorques;
  const CsvTable c = read_table_file(path, read);
  const std::size_t ct = c.column("time"), ca = c.column("tau_alpha"), cb = c.column("tau_beta"),
                    cg = c.column("tau_gamma");
  if (c.rows.size() < 2) throw InputError(c.source + ": a torque file needs at least two rows");
  TorqueSeries tt;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const double t = c.number(r, ct);
    if (!tt.t.empty() && !(t > tt.t.back()))
      throw InputError(c.where(r, ct) + ": time must increase strictly");
    tt.t.push_back(t);
    tt.tau.emplace_back(c.number(r, ca), c.number(r, cb), c.number(r, cg));
  }
  return tt;
}

void run(const Options& o) {
  const Parameters p = resolve_parameters(o.params);
  const Eigen::Vector3d q0 = posture_from_degrees(o.start_deg, "--start-deg");
  if (o.torque_file.empty() == o.end_deg.empty())
    throw InputError("simulate: give either --end-deg (a planned movement) or --torque-file");
  if (o.torque_file.empty() && any_mapping_flag(o.mapping))
    throw InputError("simulate: the column mapping (--columns, --signs, --opensim-coordinates, ...) is for --torque-file");
  if (!(o.settle >= 0.0)) throw InputError("--settle must be >= 0");

  MovementSimulationOptions so;
  so.settle_s = o.settle;
  so.output_dt = o.dt;
  so.relative_tolerance = o.rtol;
  so.absolute_tolerance = o.atol;
  // The simulation starts at rest in q0, held there by the torque at the start (for a planned
  // movement: the static torque of q0).
  SimulatedMovement m;
  try {
    m = o.end_deg.empty() ? simulate_torque_series(p, q0, read_torques(o.torque_file, o.mapping), so)
                          : simulate_planned_movement(p, q0, posture_from_degrees(o.end_deg, "--end-deg"), o.duration, so);
  } catch (const NumericalError& e) {
    throw NumericalError(std::string("simulate: ") + e.what());
  }

  CsvTable out;
  out.header = {"time",      "alpha",      "beta",       "gamma",     "alpha_dot", "beta_dot", "gamma_dot",
                "alpha_ddot", "beta_ddot", "gamma_ddot", "tau_alpha", "tau_beta",  "tau_gamma"};
  const bool planned = !m.planned.empty();
  if (planned) out.header.insert(out.header.end(), {"alpha_planned", "beta_planned", "gamma_planned"});
  for (std::size_t k = 0; k < m.t.size(); ++k) {
    std::vector<std::string> row{format_double(m.t[k])};
    for (const Eigen::Vector3d* v : {&m.q[k], &m.qd[k], &m.qdd[k], &m.tau[k]})
      for (int j = 0; j < 3; ++j) row.push_back(format_double((*v)[j]));
    if (planned)
      for (int j = 0; j < 3; ++j) row.push_back(format_double(m.planned[k][j]));
    out.rows.push_back(std::move(row));
  }
  write_table_file(o.output, out, "wristlab simulate");
  std::cerr << "simulate: " << m.t.size() << " samples, " << m.steps << " integrator steps, "
            << m.rhs_evaluations << " right-hand-side evaluations\n";
}

}  // namespace simulate_command

void add_simulate_command(CLI::App& app) {
  using namespace simulate_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Forward simulation (SUNDIALS CVODE) of a minimum-jerk movement's inverse-dynamics torques "
      "(--end-deg), or of a torque file (--torque-file: time,tau_alpha,tau_beta,tau_gamma)");
  sub->add_option("--params", o->params, "male | female | mean | FILE.toml")->capture_default_str();
  sub->add_option("--start-deg", o->start_deg, "initial posture alpha,beta,gamma [deg], at rest")
      ->delimiter(',')->expected(3)->capture_default_str();
  sub->add_option("--end-deg", o->end_deg, "final posture of the planned movement [deg]")
      ->delimiter(',')->expected(3);
  sub->add_option("--duration", o->duration, "planned movement duration [s]")->capture_default_str();
  sub->add_option("--settle", o->settle, "time simulated after the movement or torque file [s]")
      ->capture_default_str();
  sub->add_option("--torque-file", o->torque_file,
                  "CSV, .sto/.mot or .mat of torques to apply (held after its end); its columns mapped with "
                  "--columns alpha=NAME,... (read as tau_alpha, ...) or --opensim-coordinates (OpenSim's "
                  "inverse dynamics: <coordinate>_moment)");
  add_mapping_flags(sub, o->mapping, false);
  sub->add_option("--dt", o->dt, "output sample spacing [s]")->capture_default_str();
  sub->add_option("--rtol", o->rtol, "integrator relative tolerance")->capture_default_str();
  sub->add_option("--atol", o->atol, "integrator absolute tolerance")->capture_default_str();
  sub->add_option("--output", o->output,
                  "output CSV, or .sto (radians) / .mot (degrees); - for standard output (CSV)")
      ->capture_default_str();
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli

#include "ipopt_support.hpp"

#include <IpIpoptApplication.hpp>
#include <IpReturnCodes.hpp>
#include <IpSolveStatistics.hpp>

#include <exception>
#include <mutex>
#include <string>

namespace wristlab::detail {

namespace {

// MUMPS (sequential, Ipopt 3.11) keeps global state: one Ipopt solve at a time per process.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

std::string ipopt_code(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Ipopt Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Ipopt Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Ipopt Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Ipopt Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Ipopt Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "Ipopt User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Ipopt Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Ipopt Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Ipopt Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Ipopt Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Ipopt Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Ipopt Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Ipopt Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Ipopt Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Ipopt Invalid_Number_Detected";
    default: return "Ipopt status " + std::to_string(static_cast<int>(s));
  }
}

}  // namespace

IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, const IpoptSettings& s,
                   const char* caller) {
  IpoptRun run;
  const std::string who = caller;
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> opts = app->Options();
  bool set = opts->SetIntegerValue("print_level", 0) && opts->SetStringValue("sb", "yes") &&
             opts->SetNumericValue("tol", s.tolerance) &&
             opts->SetNumericValue("constr_viol_tol", s.constraint_tolerance) &&
             // Ipopt relaxes bounds (also of inequality constraints) by 1e-8 by default; keep
             // the relaxation below the violation the solvers accept.
             opts->SetNumericValue("bound_relax_factor", 0.1 * s.constraint_tolerance) &&
             opts->SetIntegerValue("max_iter", s.max_iterations) &&
             opts->SetStringValue("hessian_approximation", s.exact_hessian ? "exact" : "limited-memory") &&
             opts->SetStringValue("mu_strategy", "adaptive");
  if (set && s.mumps_mem_percent > 0)
    set = opts->SetStringValue("linear_solver", "mumps") &&
          opts->SetIntegerValue("mumps_mem_percent", s.mumps_mem_percent);
  if (!set) {
    run.summary.message = who + ": setting an Ipopt option failed";
    return run;
  }
  // An empty file name: no ipopt.opt is read from the working directory.
  if (const auto init = app->Initialize(""); init != Ipopt::Solve_Succeeded) {
    run.summary.message = who + ": IpoptApplication::Initialize: " + ipopt_code(init);
    return run;
  }
  Ipopt::ApplicationReturnStatus status;
  try {
    status = app->OptimizeTNLP(tnlp);
  } catch (const std::exception& e) {
    run.summary.message = who + ": " + e.what();
    return run;
  }
  run.optimized = true;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats)) {
    run.summary.iterations = stats->IterationCount();
    Ipopt::Index f = 0, grad = 0, g = 0, jac = 0, h = 0;
    stats->NumberOfEvaluations(f, grad, g, jac, h);
    run.summary.evaluations = f;
  }
  run.summary.message = ipopt_code(status);
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: run.summary.status = SolverStatus::kConverged; break;
    case Ipopt::Infeasible_Problem_Detected: run.summary.status = SolverStatus::kInfeasible; break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: run.summary.status = SolverStatus::kMaxIterations; break;
    default: run.summary.status = SolverStatus::kFailed; break;
  }
  return run;
}

}  // namespace wristlab::detail

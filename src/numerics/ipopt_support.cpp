#include "ipopt_support.hpp"

#include <mutex>
#include <string>

namespace wristlab::detail {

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

}  // namespace wristlab::detail

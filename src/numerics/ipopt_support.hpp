#pragma once
// What the Ipopt wrappers of numerics/ share (private to numerics/).
#include <IpReturnCodes.hpp>

#include <mutex>
#include <string>

namespace wristlab::detail {

/// Ipopt 3.11's sequential MUMPS keeps global state: one Ipopt solve at a time per process.
std::mutex& ipopt_mutex();

/// "Ipopt Solve_Succeeded", ... for a return status.
std::string ipopt_code(Ipopt::ApplicationReturnStatus s);

}  // namespace wristlab::detail

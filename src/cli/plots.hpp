#pragma once
// Plots are drawn by Python scripts in scripts/ after the numbers are written; they never change
// the numbers, and a missing matplotlib is reported, not fatal.
#include <string>
#include <vector>

namespace wristlab::cli {

/// Runs scripts/<script> with `args` under the first python3 that imports matplotlib (Debian's
/// /usr/bin/python3 first). `who` prefixes the notes printed on stderr. Returns true when the
/// plots were drawn.
bool draw_plots(const std::string& script, const std::vector<std::string>& args, const std::string& who);

}  // namespace wristlab::cli

#pragma once
/// \file io/share_dir.hpp
/// Where the ready configs (configs/), the thesis's reference data (data/) and the plot scripts
/// (scripts/) are: the share folder of an installation, wherever it was moved, or the source
/// tree for a program run from the build folder it was built in.

#include <string>

namespace wristlab {

/// The share folder, the first of:
/// 1. the environment variable WRISTLAB_DATA_DIR, when set (an InputError when it is not a
///    folder);
/// 2. `../share/wristlab` from the folder of the running executable, when it exists (an
///    installation: `P/bin/wristlab` finds `P/share/wristlab`);
/// 3. the source tree, only when the running executable sits in the build folder it was built
///    in (so an installed program never consults the source tree).
/// Throws an InputError saying what was tried when none applies.
std::string share_dir();

}  // namespace wristlab

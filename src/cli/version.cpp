// wristlab --version: the version and the versions of the solver libraries it is built with.
#include <nlopt.hpp>
#include <sstream>

#include <Eigen/Core>
#include <IpoptConfig.h>
#include <matio.h>
#include <sundials/sundials_version.h>
#include <toml++/toml.h>

#include "commands.hpp"

#ifdef WRISTLAB_HAVE_MPI
#include <mpi.h>
#endif

namespace wristlab::cli {

std::string version_text() {
  std::ostringstream os;
  os << "wristlab " << WRISTLAB_VERSION << "\n";
  // Versions of the libraries loaded at run time where they report one, else of the headers.
  char sundials[64] = "unknown";
  SUNDIALSGetVersion(sundials, sizeof sundials);
  os << "SUNDIALS " << sundials << " (CVODE)\n";
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  os << "NLopt " << major << "." << minor << "." << bugfix << "\n";
  os << "Ipopt " << IPOPT_VERSION << "\n";
  os << "Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION << "\n";
  os << "toml++ " << TOML_LIB_MAJOR << "." << TOML_LIB_MINOR << "." << TOML_LIB_PATCH << "\n";
  int matio_major = 0, matio_minor = 0, matio_release = 0;
  Mat_GetLibraryVersion(&matio_major, &matio_minor, &matio_release);
  os << "matio " << matio_major << "." << matio_minor << "." << matio_release << " (MATLAB .mat)\n";
#ifdef WRISTLAB_HAVE_MPI
  // Allowed before MPI_Init (MPI 3.0, Section 8.1.1).
  char mpi[MPI_MAX_LIBRARY_VERSION_STRING] = "";
  int length = 0;
  MPI_Get_library_version(mpi, &length);
  std::string text(mpi, static_cast<std::size_t>(length));
  os << "MPI " << text.substr(0, text.find_first_of(",\n")) << "\n";
#else
  os << "MPI: not built in\n";
#endif
  std::string s = os.str();
  s.pop_back();  // CLI11 ends the line itself
  return s;
}

}  // namespace wristlab::cli

#pragma once
/// \file common/error.hpp
/// Exceptions that carry where a problem is. The command line turns an InputError into one line
/// on stderr and exit code 2; any other std::exception is an internal failure (exit code 1).

#include <stdexcept>
#include <string>

namespace wristlab {

/// Bad input from a user: a config, a CSV file, a parameter value or a command-line option.
/// The message already names the source (file, line or row, column, key).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numerical method that failed (integrator, optimizer), with what failed and when.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wristlab

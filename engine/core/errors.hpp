// Typed errors for user input and run-time failures, raised at the boundary (STYLE.md, Ceres).
// Programmer errors use assert(); these are for things a user can cause and fix.
#pragma once

#include <stdexcept>
#include <string>

namespace aggfit {

// A config file or command-line override is wrong. what() names the file, the dotted key and
// the rule broken. CLI exit code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input data file (particle table, instrument export) is malformed. CLI exit code 3.
class DataFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The simulation produced non-finite or runaway state. CLI exit code 4.
class SimulationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output could not be written (disk full, read-only, not a directory, ...). what() names
// the file and the system's reason. Whatever was there before is intact. CLI exit code 5.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aggfit

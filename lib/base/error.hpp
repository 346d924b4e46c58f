// Error classes shared by the library and the tools; the tool runner maps them to exit codes
// (docs/cli.md): UsageError and InputError -> 2, SolverError and anything else -> 1.
#pragma once

#include <stdexcept>
#include <string>

namespace fracfsi {

// Bad command line: unknown option, missing or malformed value.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad input data: missing file, wrong format, bad dataset, invalid mesh. The message names
// the file and dataset ("mesh.h5: /mesh/points: contains NaN at row 3").
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A computation that did not succeed: divergence, singular system, cycling active set.
struct SolverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace fracfsi

// The tool runner: every fracfsi main is `return run_tool(argc, argv, opts, body);`.
// It parses options, runs the body, maps errors to exit codes with a one-line message
// (UsageError/InputError -> 2, SolverError/other -> 1) and prints the final summary line
// with wall time and peak memory (docs/cli.md).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "base/error.hpp"
#include "app/options.hpp"
#include "io/output_file.hpp"
#include "io/provenance.hpp"

namespace fracfsi {

class Run {
 public:
  explicit Run(const Options& o) : opts(o) {
    prov.tool = o.tool();
    prov.command = o.command_line();
  }
  const Options& opts;
  Provenance prov;
  // Registers a file read (its SHA-256 and history go into the output's provenance).
  const std::string& input(const std::string& path);
  // Progress and notes on stderr (silenced by --quiet).
  void log(const std::string& line) const;
  // Records a modelling decision (printed and stored in provenance under model_decisions).
  void decide(const std::string& what, const std::string& choice);
  // Declares every output of the run (option, path), checked at once before any work
  // (io/output_file.hpp: distinct files and sidecars, existing writable directories). Call once,
  // right after reading the options; open() a declared path to write it, commit() puts all in place.
  void outputs(OutputPaths paths);
  // The single -o output: outputs({{"--output", opts.output_path()}}).
  void output();
  OutputFile& open(const std::string& path);
  void commit();
  // The one-line summary printed last: "TOOL: WHAT (1.23 s, 45.6 MiB peak)".
  std::string summary;

 private:
  std::unique_ptr<OutputSet> outputs_;
};

int run_tool(int argc, char** argv, Options& opts, const std::function<void(Run&)>& body);

// Percent and ETA on stderr for long loops; silent for the first 2 s and under --quiet.
class Progress {
 public:
  Progress(const Run& run, std::string label, long total);
  void update(long done);
  ~Progress();

 private:
  const Run& run_;
  std::string label_;
  long total_;
  double t0_, last_ = 0;
  bool shown_ = false;
};

}  // namespace fracfsi

#include "app/tool.hpp"

#include <cstdio>
#include <iostream>
#include <new>
#include <stdexcept>

#include "base/error.hpp"
#include "base/memory_limit.hpp"
#include "base/parallel.hpp"
#include "base/resources.hpp"

namespace fracfsi {

const std::string& Run::input(const std::string& path) {
  for (const auto& p : prov.inputs)
    if (p == path) return path;
  prov.inputs.push_back(path);
  return path;
}

void Run::outputs(OutputPaths paths) {
  if (outputs_) throw std::logic_error("Run::outputs called twice");
  outputs_ = std::make_unique<OutputSet>(std::move(paths));
}

void Run::output() { outputs({{"--output", opts.output_path()}}); }

OutputFile& Run::open(const std::string& path) {
  if (!outputs_) throw std::logic_error("Run::open before Run::outputs");
  return outputs_->open(path);
}

void Run::commit() {
  if (!outputs_) throw std::logic_error("Run::commit before Run::outputs");
  outputs_->commit(prov);
}

void Run::log(const std::string& line) const {
  set_stage(line);
  if (!opts.quiet() && mpi_rank() == 0) std::cerr << opts.tool() << ": " << line << "\n";
}

void Run::decide(const std::string& what, const std::string& choice) {
  prov.decisions[what] = choice;
  log("model: " + what + ": " + choice);
}

namespace {
int run_body(Options& opts, const std::function<void(Run&)>& body, int argc, char** argv) {
  const std::string tool = opts.tool();
  try {
    if (!opts.parse(argc, argv)) return 0;
    // PETSc/MPI up front under mpirun or with PETSc options; the serial default stays without it.
    if (launched_parallel() || !petsc_args().empty()) petsc_initialize();
    Run run(opts);
    body(run);
    char buf[128];
    const int ranks = mpi_size();
    std::snprintf(buf, sizeof buf, " (%.3g s, %s peak%s)", wall_seconds(), human_bytes(peak_rss_bytes()).c_str(),
                  ranks > 1 ? (", rank 0 of " + std::to_string(ranks)).c_str() : "");
    if (mpi_rank() == 0) std::cout << tool << ": " << (run.summary.empty() ? "done" : run.summary) << buf << std::endl;
    return 0;
  } catch (const UsageError& e) {
    std::cerr << tool << ": error: " << e.what() << " (try '" << tool << " --help')\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return 2;
  } catch (const SolverError& e) {
    std::cerr << tool << ": failed: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    const std::string& stage = current_stage();
    std::cerr << tool << ": failed: out of memory (std::bad_alloc)" << (stage.empty() ? "" : " (last step: " + stage + ")")
              << "; see --max-memory (docs/cli.md, \"Memory\")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << tool << ": failed: " << e.what() << "\n";
    return 1;
  } catch (const std::string& e) {  // gmsh's API throws its messages as strings
    std::cerr << tool << ": failed: " << e << "\n";
    return 1;
  } catch (...) {
    std::cerr << tool << ": failed: unknown exception\n";
    return 1;
  }
}
}  // namespace

int run_tool(int argc, char** argv, Options& opts, const std::function<void(Run&)>& body) {
  wall_seconds();  // start the clock
  const int code = run_body(opts, body, argc, argv);
  std::cout.flush();
  petsc_finalize(code);  // -log_view prints here
  return code;
}

Progress::Progress(const Run& run, std::string label, long total)
    : run_(run), label_(std::move(label)), total_(total), t0_(wall_seconds()) {}

void Progress::update(long done) {
  if (run_.opts.quiet() || total_ <= 0) return;
  const double now = wall_seconds(), el = now - t0_;
  if (el < 2.0 || now - last_ < 1.0) return;
  last_ = now;
  shown_ = true;
  const double f = double(done) / double(total_);
  const double eta = f > 0 ? el * (1 - f) / f : 0;
  std::fprintf(stderr, "%s: %s: %3.0f%% (ETA %.0f s)\n", run_.opts.tool().c_str(), label_.c_str(), 100 * f, eta);
}

Progress::~Progress() {
  if (shown_ && !run_.opts.quiet())
    std::fprintf(stderr, "%s: %s: 100%% (%.1f s)\n", run_.opts.tool().c_str(), label_.c_str(), wall_seconds() - t0_);
}

}  // namespace fracfsi

// xdmf-series: one XDMF temporal collection over the step files of a load or time series, so that
// ParaView opens the whole series as one time series (docs/hdf5-layout.md).
//   xdmf-series results/rough3/step_*.h5 -o results/rough3/solid_series.xdmf --time load
//   xdmf-series results/rough3/step_*.h5 -o results/rough3/fluid_series.xdmf --root /fluid
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "app/tool.hpp"
#include "io/h5file.hpp"
#include "io/operator_io.hpp"
#include "io/temp_files.hpp"
#include "io/xdmf_writer.hpp"

using namespace fracfsi;

namespace {
bool is_directory(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
}  // namespace

int main(int argc, char** argv) {
  Options opts("xdmf-series", "STEP.h5... -o SERIES.xdmf [--root GROUP] [--time load|time|step|index]",
               "Writes an XDMF3 temporal collection of the meshes and fields of several fracfsi files (load or time\n"
               "steps, in the order given), each at its time value: the /state attribute `load`, `time` or `step`\n"
               "of fsi-step's state files, or the position in the list (index). The steps are referenced by their base\n"
               "names: keep SERIES.xdmf in the steps' folder.");
  opts.positionals("STEP", "fracfsi .h5 files with a mesh (the same mesh layout in each)", 1, 100000);
  opts.output(true);
  opts.option("root", "GROUP", "the mesh under GROUP/mesh, e.g. /fluid for the fluid of a state file", "");
  opts.option("time", "KIND", "load, time, step (attributes of /state) or index", "load");
  return run_tool(argc, argv, opts, [&](Run& run) {
    // 1. Options.
    const std::string out = opts.get("output"), root = opts.get("root"), kind = opts.get("time");
    if (out.size() < 5 || out.substr(out.size() - 5) != ".xdmf") throw UsageError("option '-o': expected SERIES.xdmf");
    // The output, checked before any work as every tool's outputs (io/output_file.hpp).
    if (is_directory(out)) throw UsageError("option '--output': " + out + ": is a directory; give a file name");
    const auto slash = out.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : out.substr(0, slash));
    if (!is_directory(dir)) throw InputError("option '--output': " + out + ": the directory " + dir + " does not exist");
    if (access(dir.c_str(), W_OK) != 0) throw InputError("option '--output': " + out + ": the directory " + dir + " is not writable");
    if (kind != "load" && kind != "time" && kind != "step" && kind != "index")
      throw UsageError("option '--time': expected load, time, step or index, got '" + kind + "'");
    // 2. The time value of every step.
    std::vector<std::pair<double, std::string>> steps;
    for (std::size_t k = 0; k < opts.inputs().size(); ++k) {
      const std::string path = run.input(opts.inputs()[k]);
      const h5::File f = h5::File::open_read(path);
      if (!f.is_group(root + "/mesh/cells")) throw InputError(f.where(root + "/mesh") + "missing group (no mesh here)");
      double t = double(k);
      if (kind != "index") {
        if (!f.has_attr("/state", kind))
          throw InputError(f.where("/state") + "missing attribute '" + kind + "' (use --time index)");
        t = f.attr_double("/state", kind);
        if (!std::isfinite(t))  // ParaView cannot order Time Value="nan"
          throw InputError(f.where("/state") + "attribute '" + kind + "' is not a finite number (use --time index)");
      }
      steps.emplace_back(t, path);
    }
    // 3. Write under a temporary name and rename.
    // (OUT.tmp.HOST.PID: removed on SIGINT/SIGTERM/SIGHUP, or by a later run once its PID is dead).
    remove_stale_temps({out});
    const std::string tmp = out + temp_suffix_for_this_process();
    register_temp_file(tmp);
    try {
      write_xdmf_series(steps, tmp, root);
      if (std::rename(tmp.c_str(), out.c_str()) != 0) throw InputError(out + ": cannot rename into place");
    } catch (...) {
      std::remove(tmp.c_str());
      unregister_temp_file(tmp);
      throw;
    }
    unregister_temp_file(tmp);
    run.summary = "wrote " + out + ": " + std::to_string(steps.size()) + " steps (" + kind + ")";
  });
}

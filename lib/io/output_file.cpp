#include "io/output_file.hpp"

#include <unistd.h>

#include <cstdio>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "io/xdmf_writer.hpp"

namespace fracfsi {

namespace {
std::string sidecar_for(const std::string& path, const std::string& suffix) {
  const std::string x = xdmf_path_for(path);
  return x.substr(0, x.size() - 5) + suffix + ".xdmf";
}
// ".tmpPID" with rank 0's pid: all ranks name the same temporary files.
std::string temp_suffix() {
  std::string s = ".tmp" + std::to_string(getpid());
  mpi_broadcast(s);
  return s;
}
// Errors name the output as given (-o), not the temporary file.
h5::File create_temp(const std::string& path, const std::string& tmp) {
  if (xdmf_path_for(path) == path || xdmf_boundaries_path_for(path) == path)  // e.g. -o out.xdmf
    throw UsageError(path + ": output name is also the name of its XDMF sidecar; give an .h5 name");
  try {
    return mpi_size() > 1 ? h5::File::create_parallel(tmp) : h5::File::create(tmp);
  } catch (const InputError&) {
    throw InputError(path + ": cannot create output file (missing directory or no write permission)");
  }
}
}  // namespace

OutputFile::OutputFile(const std::string& path)
    : path_(path), suffix_(temp_suffix()), tmp_(path + suffix_), file_(create_temp(path, tmp_)) {}

OutputFile::~OutputFile() {
  if (committed_) return;
  // Any failing rank removes the temporaries; it abandons a parallel file rather than wait for the
  // others in its collective close, and the tool aborts all ranks (petsc_finalize).
  file_.abandon();
  std::remove(tmp_.c_str());
  // commit() may have written the temporary sidecars before failing (e.g. the rename)
  std::remove(temp(xdmf_path_for(path_)).c_str());
  std::remove(temp(xdmf_boundaries_path_for(path_)).c_str());
  for (const auto& [root, suffix] : extra_) std::remove(temp(sidecar_for(path_, suffix)).c_str());
}

void OutputFile::add_sidecar(const std::string& root, const std::string& suffix) { extra_.emplace_back(root, suffix); }

void OutputFile::commit(const Provenance& p) {
  write_provenance(file_, p);
  file_.close();  // collective on a parallel file
  if (mpi_rank() != 0) {
    committed_ = true;
    mpi_barrier();  // returns when rank 0 has put the file in place
    return;
  }
  const std::string x = xdmf_path_for(path_), xb = xdmf_boundaries_path_for(path_);
  std::vector<std::string> written, extra;
  {
    const auto f = h5::File::open_read(tmp_);
    written = write_xdmf(f, path_, temp(x), temp(xb));
    for (const auto& [root, suffix] : extra_) {
      const std::string xs = sidecar_for(path_, suffix);
      if (!write_xdmf(f, path_, temp(xs), "", root).empty()) extra.push_back(xs);
    }
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw InputError(path_ + ": cannot rename output into place");
  committed_ = true;
  for (const auto& w : written) {
    const std::string final_name = w == temp(x) ? x : xb;
    if (std::rename(w.c_str(), final_name.c_str()) != 0) throw InputError(final_name + ": cannot write sidecar");
  }
  if (written.size() < 2) std::remove(xb.c_str());  // no stale sidecar from an earlier run
  for (const auto& xs : extra)
    if (std::rename(temp(xs).c_str(), xs.c_str()) != 0) throw InputError(xs + ": cannot write sidecar");
  mpi_barrier();
}

}  // namespace fracfsi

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
std::string temp_name(const std::string& path) { return path + ".tmp" + std::to_string(getpid()); }
// Errors name the output as given (-o), not the temporary file.
h5::File create_temp(const std::string& path, const std::string& tmp) {
  if (xdmf_path_for(path) == path || xdmf_boundaries_path_for(path) == path)  // e.g. -o out.xdmf
    throw UsageError(path + ": output name is also the name of its XDMF sidecar; give an .h5 name");
  if (mpi_rank() != 0) return h5::File::create_in_memory(tmp);  // rank 0 writes (docs/scale.md)
  try {
    return h5::File::create(tmp);
  } catch (const InputError&) {
    throw InputError(path + ": cannot create output file (missing directory or no write permission)");
  }
}
}  // namespace

OutputFile::OutputFile(const std::string& path)
    : path_(path), tmp_(temp_name(path)), file_(create_temp(path, tmp_)) {}

OutputFile::~OutputFile() {
  if (committed_) return;
  file_.close();
  std::remove(tmp_.c_str());
  // commit() may have written the temporary sidecars before failing (e.g. the rename)
  std::remove(temp_name(xdmf_path_for(path_)).c_str());
  std::remove(temp_name(xdmf_boundaries_path_for(path_)).c_str());
  for (const auto& [root, suffix] : extra_) std::remove(temp_name(sidecar_for(path_, suffix)).c_str());
}

void OutputFile::add_sidecar(const std::string& root, const std::string& suffix) { extra_.emplace_back(root, suffix); }

void OutputFile::commit(const Provenance& p) {
  write_provenance(file_, p);
  if (mpi_rank() != 0) {  // the in-memory copy of a rank > 0
    file_.close();
    committed_ = true;
    return;
  }
  const std::string x = xdmf_path_for(path_), xb = xdmf_boundaries_path_for(path_);
  const auto written = write_xdmf(file_, path_, temp_name(x), temp_name(xb));
  std::vector<std::string> extra;
  for (const auto& [root, suffix] : extra_) {
    const std::string xs = sidecar_for(path_, suffix);
    if (!write_xdmf(file_, path_, temp_name(xs), "", root).empty()) extra.push_back(xs);
  }
  file_.close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw InputError(path_ + ": cannot rename output into place");
  committed_ = true;
  for (const auto& w : written) {
    const std::string final_name = w == temp_name(x) ? x : xb;
    if (std::rename(w.c_str(), final_name.c_str()) != 0) throw InputError(final_name + ": cannot write sidecar");
  }
  if (written.size() < 2) std::remove(xb.c_str());  // no stale sidecar from an earlier run
  for (const auto& xs : extra)
    if (std::rename(temp_name(xs).c_str(), xs.c_str()) != 0) throw InputError(xs + ": cannot write sidecar");
}

}  // namespace fracfsi

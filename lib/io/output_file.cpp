#include "io/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "base/path.hpp"
#include "io/temp_files.hpp"
#include "io/xdmf_writer.hpp"

namespace fracfsi {

namespace {
std::string sidecar_for(const std::string& path, const std::string& suffix) {
  const std::string x = xdmf_path_for(path);
  return x.substr(0, x.size() - 5) + suffix + ".xdmf";
}
// Errors name the output as given (-o), not the temporary file.
h5::File create_temp(const std::string& path, const std::string& tmp) {
  if (xdmf_path_for(path) == path || xdmf_boundaries_path_for(path) == path)  // e.g. -o out.xdmf
    throw UsageError(path + ": output name is also the name of its XDMF sidecar; give an .h5 name");
  register_temp_file(tmp);
  try {
    return mpi_size() > 1 ? h5::File::create_parallel(tmp) : h5::File::create(tmp);
  } catch (const InputError&) {
    throw InputError(path + ": cannot create output file (missing directory or no write permission)");
  }
}
bool exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0;
}
// The sidecar suffixes a sibling output may own (OutputFile's boundaries sidecar, fsi-step's fluid).
constexpr const char* kSidecarSuffixes[] = {"_boundaries", "_fluid"};
}  // namespace

OutputFile::OutputFile(const std::string& path)
    : path_(path), suffix_(temp_suffix_for_this_process()), tmp_(path + suffix_), file_(create_temp(path, tmp_)) {
  if (mpi_rank() == 0) remove_stale_temps({path_, xdmf_path_for(path_), xdmf_boundaries_path_for(path_)});
}

OutputFile::~OutputFile() {
  if (committed_) return;
  // Any failing rank removes the temporaries; it abandons a parallel file rather than wait for the
  // others in its collective close, and the tool aborts all ranks (petsc_finalize).
  file_.abandon();
  std::remove(tmp_.c_str());
  unregister_temp_file(tmp_);
  // prepare() may have written temporary sidecars before failing (e.g. the rename)
  for (const auto& t : sidecar_temps_) {
    std::remove(t.c_str());
    unregister_temp_file(t);
  }
}

void OutputFile::add_sidecar(const std::string& root, const std::string& suffix) {
  extra_.emplace_back(root, suffix);
  if (mpi_rank() == 0) remove_stale_temps({sidecar_for(path_, suffix)});
}

void OutputFile::commit(const Provenance& p) {
  prepare(p);
  publish();
}

void OutputFile::prepare(const Provenance& p) {
  write_provenance(file_, p);
  file_.close();  // collective on a parallel file
  prepared_ = true;
  if (mpi_rank() != 0) return;
  const std::string x = xdmf_path_for(path_), xb = xdmf_boundaries_path_for(path_);
  const auto f = h5::File::open_read(tmp_);
  auto write = [&](const std::string& final_name, const std::string& facets, const std::string& root) {
    for (const auto& n : {final_name, facets})
      if (!n.empty()) {
        register_temp_file(temp(n));
        sidecar_temps_.push_back(temp(n));
      }
    const auto w = write_xdmf(f, path_, temp(final_name), facets.empty() ? "" : temp(facets), root);
    for (const auto& t : w) sidecars_.push_back(t == temp(final_name) ? final_name : facets);
  };
  write(x, xb, "");
  for (const auto& [root, suffix] : extra_) write(sidecar_for(path_, suffix), "", root);
}

void OutputFile::publish() {
  if (!prepared_) throw std::logic_error("OutputFile::publish before prepare");
  if (mpi_rank() != 0) {
    committed_ = true;
    mpi_barrier();  // returns when rank 0 has put the file in place
    return;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw InputError(path_ + ": cannot rename output into place");
  unregister_temp_file(tmp_);
  committed_ = true;
  bool boundaries = false;
  for (const auto& s : sidecars_) {
    if (std::rename(temp(s).c_str(), s.c_str()) != 0) throw InputError(s + ": cannot write sidecar");
    unregister_temp_file(temp(s));
    boundaries |= s == xdmf_boundaries_path_for(path_);
  }
  if (!boundaries) std::remove(xdmf_boundaries_path_for(path_).c_str());  // no stale sidecar from an earlier run
  mpi_barrier();
}

void validate_output_paths(const OutputPaths& outputs) {
  std::map<std::string, std::string> owner;  // canonical file name -> option that writes it
  for (const auto& [opt, path] : outputs) {
    const std::string what = "option '" + opt + "'";
    if (path.empty()) throw UsageError(what + ": empty output name");
    struct stat st {};
    if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw UsageError(what + ": " + path + ": is a directory; give a file name");
    const std::string dir = path_dir(path);
    char real[PATH_MAX];
    if (!realpath(dir.c_str(), real))
      throw InputError(what + ": " + path + ": the directory " + dir + " does not exist");
    if (access(real, W_OK) != 0) throw InputError(what + ": " + path + ": the directory " + dir + " is not writable");
    const std::string x = xdmf_path_for(path);
    if (x == path || xdmf_boundaries_path_for(path) == path)
      throw UsageError(what + ": " + path + ": output name is also the name of its XDMF sidecar; give an .h5 name");
    const std::string stem = x.substr(0, x.size() - 5);
    for (const char* suf : kSidecarSuffixes) {
      const std::string s = suf;
      if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0) {
        const std::string sibling = stem.substr(0, stem.size() - s.size()) + ".h5";
        if (exists(sibling))
          throw UsageError(what + ": " + path + ": would overwrite " + x + ", the " + s.substr(1) + " sidecar of " +
                           sibling + "; choose another name");
      }
    }
    for (const auto& name : {path, x, xdmf_boundaries_path_for(path)}) {
      const std::string key = std::string(real) + "/" + path_base(name);
      const auto [it, fresh] = owner.emplace(key, opt);
      if (!fresh)
        throw UsageError(what + " and option '" + it->second + "' write the same file " + name +
                         " (outputs and their XDMF sidecars must differ)");
    }
  }
}

OutputSet::OutputSet(OutputPaths outputs) : paths_(std::move(outputs)) { validate_output_paths(paths_); }

OutputFile& OutputSet::open(const std::string& path) {
  bool declared = false;
  for (const auto& o : paths_) declared |= o.second == path;
  if (!declared) throw std::logic_error("OutputSet::open: undeclared output " + path);
  files_.push_back(std::make_unique<OutputFile>(path));
  return *files_.back();
}

void OutputSet::commit(const Provenance& p) {
  for (auto& f : files_) f->prepare(p);
  for (auto& f : files_) f->publish();
}

}  // namespace fracfsi

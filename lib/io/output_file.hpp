// An output file written under a temporary name and renamed into place on commit(), with its
// XDMF sidecar(s): an interrupted or failed tool never leaves a half-written OUT.h5 behind.
// Under MPI all ranks write it together with parallel HDF5 (docs/scale.md "Parallel HDF5 output").
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/h5file.hpp"
#include "io/provenance.hpp"

namespace fracfsi {

class OutputFile {
 public:
  explicit OutputFile(const std::string& path);  // collective under MPI
  OutputFile(const OutputFile&) = delete;
  ~OutputFile();  // removes the temporary files unless committed

  h5::File& h5() { return file_; }
  const std::string& path() const { return path_; }
  // A further mesh in the file under ROOT/mesh (mesh_io.hpp): commit() also writes NAME<suffix>.xdmf
  // for it (e.g. root "/fluid", suffix "_fluid": state.h5 -> state_fluid.xdmf).
  void add_sidecar(const std::string& root, const std::string& suffix);
  // Writes provenance, closes, writes the sidecars and renames everything into place (collective;
  // rank 0 writes the sidecars and renames): prepare(p) then publish().
  void commit(const Provenance& p);
  // The two halves of commit, for an OutputSet: everything written under temporary names...
  void prepare(const Provenance& p);
  // ... then renamed into place.
  void publish();

 private:
  std::string temp(const std::string& name) const { return name + suffix_; }
  std::string path_, suffix_, tmp_;  // tmp_ = path_ + suffix_, the same on all ranks
  std::vector<std::pair<std::string, std::string>> extra_;  // (root, suffix)
  std::vector<std::string> sidecars_;       // final names of the prepared sidecars
  std::vector<std::string> sidecar_temps_;  // their temporary names (removed unless committed)
  h5::File file_;
  bool prepared_ = false, committed_ = false;
};

// Every output of one tool run (-o, --solid-output, --fluid-mesh, ...), checked before any work:
// distinct files, sidecars included; no directory; an existing, writable directory; no name that
// would overwrite a sibling's sidecar (x_boundaries.h5 beside x.h5). UsageError/InputError naming
// the option. commit() writes all under temporary names first, then renames them all: a failure
// leaves none of them changed.
using OutputPaths = std::vector<std::pair<std::string, std::string>>;  // (option, path)
void validate_output_paths(const OutputPaths& outputs);

class OutputSet {
 public:
  explicit OutputSet(OutputPaths outputs);  // validates
  OutputFile& open(const std::string& path);  // a declared path; creates its temporary file
  void commit(const Provenance& p);           // every opened file

 private:
  OutputPaths paths_;
  std::vector<std::unique_ptr<OutputFile>> files_;
};

}  // namespace fracfsi

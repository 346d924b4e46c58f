// An output file written under a temporary name and renamed into place on commit(), with its
// XDMF sidecar(s): an interrupted or failed tool never leaves a half-written OUT.h5 behind.
// Under MPI all ranks write it together with parallel HDF5 (docs/scale.md "Parallel HDF5 output").
#pragma once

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
  // rank 0 writes the sidecars and renames).
  void commit(const Provenance& p);

 private:
  std::string temp(const std::string& name) const { return name + suffix_; }
  std::string path_, suffix_, tmp_;  // tmp_ = path_ + suffix_, the same on all ranks
  std::vector<std::pair<std::string, std::string>> extra_;  // (root, suffix)
  h5::File file_;
  bool committed_ = false;
};

}  // namespace fracfsi

// An output file written under a temporary name and renamed into place on commit(), with its
// XDMF sidecar(s): an interrupted or failed tool never leaves a half-written OUT.h5 behind.
#pragma once

#include <string>

#include "io/h5file.hpp"
#include "io/provenance.hpp"

namespace fracfsi {

class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  OutputFile(const OutputFile&) = delete;
  ~OutputFile();  // removes the temporary files unless committed

  h5::File& h5() { return file_; }
  const std::string& path() const { return path_; }
  // Writes provenance, closes, writes the sidecars and renames everything into place.
  void commit(const Provenance& p);

 private:
  std::string path_, tmp_;
  h5::File file_;
  bool committed_ = false;
};

}  // namespace fracfsi

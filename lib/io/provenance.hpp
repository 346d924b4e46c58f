// Provenance on the root group of every output (docs/hdf5-layout.md): fracfsi_version, tool,
// command, created, inputs with SHA-256, wall_time_s, peak_rss_bytes, hdf5_driver, and an NCO-style
// `history` (newest line first, followed by the histories of the inputs) that accumulates along a pipeline.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/h5file.hpp"

namespace fracfsi {

struct Provenance {
  std::string tool;
  std::string command;                               // the whole command line
  std::vector<std::string> inputs;                   // files read
  std::map<std::string, std::string> decisions;      // what was modelled and why (model choices)
};

void write_provenance(h5::File& f, const Provenance& p);
std::string read_history(const std::string& path);   // "" if absent or not HDF5

}  // namespace fracfsi

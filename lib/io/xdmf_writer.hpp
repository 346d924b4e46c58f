// XDMF3 sidecars so that ParaView (and meshio) open fracfsi .h5 files directly.
// NAME.xdmf: the volume cells with every /fields entry and the region tag (one Uniform grid when
// the mesh has a single cell type, as meshio expects; a spatial collection otherwise).
// NAME_boundaries.xdmf: the boundary facets with their boundary tag.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/h5file.hpp"

namespace fracfsi {

// Writes the sidecars of `f`, whose final file name is `h5_name` (referenced by its basename, so
// sidecars live beside the .h5): cells to `cells_path`, facets (if any) to `facets_path`.
// Returns the paths written. `root`: the mesh under ROOT/mesh with ROOT/fields (mesh_io.hpp); an
// empty `facets_path` skips the facets.
std::vector<std::string> write_xdmf(const h5::File& f, const std::string& h5_name, const std::string& cells_path,
                                    const std::string& facets_path, const std::string& root = "");
// NAME.h5 -> NAME.xdmf and NAME_boundaries.xdmf
std::string xdmf_path_for(const std::string& h5_path);
std::string xdmf_boundaries_path_for(const std::string& h5_path);

// A temporal collection over several fracfsi .h5 files (load or time steps): (time, h5 path).
void write_xdmf_series(const std::vector<std::pair<double, std::string>>& steps, const std::string& xdmf_path,
                       const std::string& root = "");

}  // namespace fracfsi

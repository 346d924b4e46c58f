// Meshes and fields in the HDF5 contract (docs/hdf5-layout.md) and mesh input from any format:
// fracfsi .h5 or gmsh .msh, chosen by content (HDF5 signature) and extension.
#pragma once

#include <string>
#include <vector>

#include "io/h5file.hpp"
#include "mesh/field.hpp"
#include "mesh/lookup.hpp"  // region_cells, boundary_facets (by name, with the file as context)
#include "mesh/mesh.hpp"

namespace fracfsi {

// `root` places the layout under a group: "" (the file's mesh: /mesh, /fields) or e.g. "/fluid"
// (/fluid/mesh, /fluid/fields: a second mesh in one file, as in fsi-step's state files).
void write_mesh(h5::File& f, const Mesh& m, const std::string& root = "");
Mesh read_mesh_h5(const h5::File& f, const std::string& root = "");  // validated
Mesh read_mesh(const std::string& path);         // .h5 or .msh, validated; InputError otherwise

void write_field(h5::File& f, const Field& fld, const std::string& root = "");
Field read_field(const h5::File& f, const std::string& name, const Mesh& m,
                 const std::string& root = "");  // checks size vs mesh
std::vector<std::string> field_names(const h5::File& f, const std::string& root = "");
bool has_field(const h5::File& f, const std::string& name, const std::string& root = "");

}  // namespace fracfsi

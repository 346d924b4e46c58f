// Validation of a mesh read from a file: finite coordinates, connectivity in range, no inverted
// or degenerate cells, region/boundary ids in range. Throws InputError naming `source`.
#pragma once

#include <string>

#include "mesh/mesh.hpp"

namespace fracfsi {

void validate_mesh(const Mesh& m, const std::string& source);

}  // namespace fracfsi

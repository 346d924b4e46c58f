// Structured box mesher: quadrilaterals/hexahedra (or triangles/tetrahedra, each box cell split)
// with named sides left/right (x), bottom/top (y), front/back (z, 3D only) and the region "domain".
#pragma once

#include <array>

#include "mesh/mesh.hpp"

namespace fracfsi {

struct BoxSpec {
  int dim = 2;
  std::array<double, 3> lo{0, 0, 0};
  std::array<double, 3> hi{1, 1, 1};
  std::array<int, 3> n{1, 1, 1};  // cells per direction
  bool simplex = false;          // split into triangles (2 per quad) / tetrahedra (6 per hex, Kuhn)
};

Mesh make_box(const BoxSpec& spec);

// The memory make_box and writing its mesh take (bytes, a double: it may exceed 2^63): points
// (3 doubles), cells (64-bit node ids and a cell id), boundary facets (ids and nodes), each held
// twice (the mesh and the HDF5 write's copy).
double box_memory_bytes(const BoxSpec& spec);

}  // namespace fracfsi

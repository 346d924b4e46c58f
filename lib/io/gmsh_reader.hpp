// Reader for gmsh .msh meshes: MSH 4.1 and MSH 2.2 (2.0/2.1 share its layout), ASCII and binary.
//
// The parser is hand-written and defensive (it is fuzzed by fuzz/fuzz_gmsh_reader.cpp): it keeps
// no global state, never reads past the buffer, caps every count by what the rest of the file
// can hold, and reports every malformed input as InputError "FILE: line N: expected ..., got ..."
// (or "FILE: byte N: ..." inside binary data).
//
// Mapping onto fracfsi::Mesh:
//  * dim = the highest dimension of any element in the file (must be 2 or 3).
//  * Elements of dimension dim -> Mesh::cells, one block per type, blocks in CellType order
//    (triangle, quadrilateral / tetrahedron, hexahedron); within a block the file order is kept.
//    Elements of dimension dim-1 -> Mesh::facets (line / triangle, quadrilateral) likewise.
//    Lower-dimensional elements (points, edges of a 3D mesh) are ignored. Only first-order
//    elements are read; a dim or dim-1 element of another type (prism, pyramid, 10-node tet, ...)
//    is an InputError naming the gmsh type.
//  * Physical groups of dimension dim -> Mesh::regions, of dimension dim-1 -> Mesh::boundaries,
//    keyed by physical name, or "region_<tag>" / "boundary_<tag>" when unnamed. An element in
//    several physical groups is in each (MSH 4.1: through $Entities; MSH 2.2 writes such an element
//    once per group and the copies are merged). If no cell is in any physical group, all cells
//    form the region "domain". Facets need not lie on the boundary (fracture surfaces may not).
//  * Nodes: only nodes referenced by a cell or facet are kept, numbered 0..N-1 in ascending gmsh
//    node tag order (gmsh tags may be sparse). Coordinates must be finite. A 2D mesh must lie in
//    the plane z = 0 (|z| <= 1e-8 * x/y extent, then z is set to exactly 0); a surface mesh in 3D
//    is an InputError.
//  * Cells are oriented positively (mesh.hpp): triangles/quadrilaterals counter-clockwise,
//    tetrahedra and hexahedra with positive volume; inverted cells are renumbered. Boundary facets
//    (on exactly one cell) are oriented outward, counter-clockwise seen from outside as in box.cpp
//    (gmsh orients them by their geometric entity, e.g. the z = 0 face of a box inward); facets on
//    two cells (interfaces, fractures) or on none keep the file's node order.
//  * Not supported (InputError): MSH 4.0 and 3.0, partitioned meshes ($PartitionedEntities),
//    binary files whose size_t is not 8 bytes. Unknown sections ($NodeData, $Periodic, ...) are
//    skipped.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>

#include "mesh/mesh.hpp"

namespace fracfsi {

// Read the .msh file at `path`; errors name `path`.
Mesh read_gmsh(const std::string& path);

// Parse .msh content (any supported variant) from a stream or a byte buffer; errors name `name`.
Mesh read_gmsh(std::istream& in, const std::string& name);
Mesh read_gmsh_bytes(std::string_view data, const std::string& name);

// Reference reader through the gmsh C++ API (gmsh::open, getNodes, getElements, physical groups),
// mapped exactly as above. Use it to cross-check read_gmsh; it is not hardened: gmsh's own reader
// can crash or hang on corrupt files. Calls gmsh::initialize/finalize, so it must not run while
// other code uses the gmsh API (calls of this function are serialised by a mutex).
Mesh read_gmsh_with_api(const std::string& path);

}  // namespace fracfsi

// Nodal values of a contact state's gap where it is not defined. solve-contact writes the deformed gap
// only at the non-mortar nodes that carry a contact row (/fields/constrained = 1); rim nodes whose
// support projects only partly onto the mortar side and nodes without a projection read 0 there,
// which is not contact (docs/contact.md). The Reynolds routes (docs/reynolds.md) give such nodes the
// mean value of their defined neighbours, front by front from the defined nodes: a discrete
// nearest-neighbour extension over the surface's triangles.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/h5file.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

// values[i] for the nodes with !defined[i], from the triangles' node graph; nodes not connected to a
// defined one keep their value. Returns the number of nodes given a value. InputError naming `what`
// when no node is defined.
Index extend_from_defined(std::vector<double>& values, const std::vector<std::array<Index, 3>>& triangles,
                         std::vector<char> defined, const std::string& what);

// The same on a surface's triangles (cell block 0 of `surface`).
Index extend_from_defined(std::vector<double>& values, const Mesh& surface, std::vector<char> defined,
                          const std::string& what);

// 1 at the nodes of `solid` whose gap is defined: the state's /fields/constrained; a state written
// before that field existed: the nodes with a non-zero gap or in contact (/fields/active; a free
// constrained node with a gap of exactly 0.0 does not occur in floating point). Empty: neither field.
Eigen::VectorXd read_constrained(const h5::File& f, const Mesh& solid, const Eigen::VectorXd& gap);

}  // namespace fracfsi

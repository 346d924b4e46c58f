// A surface in space as a flat mesh for the HDF5 layout (docs/reynolds.md, "Output"): the layout's
// meshes have cells of the mesh's dimension, so a surface triangulation in 3D is written in the
// coordinates of its best-fit plane (principal axes of its nodes; the plane normal to the middle
// axis where a triangle is perpendicular to the best-fit one), each triangle oriented
// counter-clockwise there, with its positions in space kept as a point field.
#pragma once

#include <string>

#include "mesh/mesh.hpp"

namespace fracfsi {

// dim 2 mesh: points (s, t, 0) in the best-fit plane through the centroid, the same triangles (two
// nodes swapped where the projection reverses them), facets and sets. `position` gets the points in
// space (N x 3). InputError naming `source` when a triangle projects to (almost) nothing: the
// surface is not a graph over one plane (a network of planes at large angles).
Mesh planar_chart(const Mesh& surface, Eigen::MatrixXd& position, const std::string& source);

}  // namespace fracfsi

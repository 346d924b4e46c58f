// The bodies of a multibody mesh (connected components of its volume cells) and the check that
// every body is held against rigid motion by its Dirichlet conditions and active contact
// constraints: the constraint rows restricted to the rigid motions of all bodies must have full
// rank (otherwise K restricted to the free dofs is singular and Cholesky fails).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi::solid {

struct Body {
  std::string name;              // "body 1 (region 'upper')"
  std::vector<Index> cells;      // global cell ids
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // vertex average
  double size = 1;               // bounding-box diagonal (m)
};

struct Bodies {
  std::vector<Body> list;
  std::vector<int> node_body;    // body of each mesh point, -1 for points in no cell
  int size() const { return int(list.size()); }
};

// Connected components through shared nodes; named by the smallest region that holds them.
Bodies find_bodies(const Mesh& mesh);

// One linear constraint on displacements: sum_j coef_j u(node_j, comp_j) (= prescribed).
struct ConstraintRow {
  std::vector<Index> nodes;
  std::vector<Eigen::Vector3d> coef;  // per node, the dim components
};

// Throws SolverError naming each body with a free rigid motion, given all constraint rows
// (Dirichlet dofs and active contact constraints). `has_dirichlet` / `has_contact` per body
// sharpen the message.
void check_rigid_motions(const Mesh& mesh, const Bodies& bodies, const std::vector<ConstraintRow>& rows,
                         const std::vector<char>& has_dirichlet, const std::vector<char>& has_contact);

}  // namespace fracfsi::solid

// The discrete contact constraints of all pairs (paper eq_contact_constr_discrete), one per
// non-mortar node k that the projection reached:
//   n_k . (u(k) - sum_i T_ki u(i)) <= g_k,   i over the mortar nodes, T = T_C = D^-1 B (dual mortar,
// Wohlmuth 2000; transfer/mortar.hpp), so the multiplier of node k is a nodal quantity with weight D_kk.
// When k is active the constraint is an equality that is solved for one displacement component of
// node k (the one most aligned with n_k that no Dirichlet condition prescribes): the change of basis
// of Wohlmuth & Krause 2003 / Dickopf & Krause 2009 that removes the multiplier (no saddle point).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "fe/dirichlet.hpp"
#include "mesh/mesh.hpp"
#include "transfer/mortar.hpp"

namespace fracfsi::solid {

struct ContactPair {
  std::string mortar, nonmortar;  // boundary names (Gamma_1, Gamma_2)
  std::string name() const { return mortar + ":" + nonmortar; }
};

// "MORTAR:NONMORTAR" -> pair (UsageError naming --contact otherwise).
ContactPair parse_contact_pair(const std::string& text);

struct ContactNode {
  int pair = 0;
  Index node = -1;                            // non-mortar mesh node
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double gap = 0;                             // g_k (m), < 0 when initially penetrating
  double weight = 0;                          // D_kk (m in 2D, m^2 in 3D)
  std::vector<Index> mortar_nodes;            // nonzeros of row k of T_C
  std::vector<double> T;
  int component = -1;                         // component solved for when active
};

struct ContactSystem {
  std::vector<ContactPair> pairs;
  std::vector<ContactNode> nodes;
  std::vector<Index> dropped;                 // non-mortar nodes whose normal component is prescribed
  std::vector<Index> partial;                 // non-mortar nodes whose support is only partly projected
  Index merged = 0;                           // rows merged from several pairs (node non-mortar in each)
};

// Collects the rows of the mortar operators (ops[p] for pairs[p]). A node non-mortar in several pairs
// gets one merged row (the pairs' D_kk, B_k., D g, D n added; reported under its first pair).
// SolverError if a pair's projection found nothing; InputError if a node is non-mortar in one pair and
// mortar in another.
ContactSystem make_contact_system(const Mesh& mesh, const std::vector<ContactPair>& pairs,
                                  const std::vector<MortarOperator>& ops, const DirichletBC& bc);

// What the contact system leaves out or merges, as (what, choice) model decisions for Run::decide:
// nodes with a prescribed normal displacement, rim nodes, rows merged across pairs.
std::vector<std::pair<std::string, std::string>> contact_decisions(const ContactSystem& cs);

// The force on the mortar side that balances forces f on the non-mortar nodes of the contact rows,
// spread by each row of T_C as the contact force is (ContactProblem's F_c): F(i) = -sum_k T_ki f(k).
// f and the result are dof-ordered (node * dim + comp); entries of nodes without a row are not spread.
Eigen::VectorXd mortar_reaction(const ContactSystem& cs, int dim, const Eigen::VectorXd& f);

// Mortar operator of a conforming interface: nonmortar node k coincides with a mortar node, T = I
// (a permutation), D_kk = nodal area, normals = area-weighted outward facet normals of the non-mortar
// side, gap = 0. For tests and matching meshes; assemble_mortar (transfer/mortar.hpp) does the general case.
MortarOperator matching_mortar(const Mesh& mesh, const std::string& mortar, const std::string& nonmortar,
                               double tolerance = 1e-12);

}  // namespace fracfsi::solid

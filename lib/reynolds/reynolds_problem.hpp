// The Reynolds (local cubic law) problem on a fracture surface (docs/reynolds.md):
//   div( a^3 / (12 mu) grad p ) = 0,   p = P_B on the pressure boundaries, no flow elsewhere,
// with the triangles touching a contact node (a <= contact_aperture) impermeable.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "la/linear_solver.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

struct ReynoldsParameters {
  double viscosity = 1e-3;         // mu, Pa s
  double density = 1000;           // rho, kg/m^3 (only the validity estimate, reynolds_validity.hpp)
  double contact_aperture = 0;     // a_min, m: nodes with a <= a_min are in contact
  std::string linear_solver = "cholmod";  // la/linear_solver.hpp kind (the matrix is SPD)
};

struct ReynoldsBoundaryConditions {
  std::map<std::string, double> pressure;  // boundary name -> p (Pa); a node on two: the first name
  std::vector<std::string> no_flow;        // named no-flow boundaries (the natural condition; reported)
};

struct ReynoldsSolution {
  Eigen::VectorXd pressure;       // per node, Pa (0 where the node is not in the system)
  std::vector<char> active;       // per node: 1 if in the system (open and connected to a pressure boundary)
  std::vector<char> open;         // per triangle: 1 if permeable (no contact node)
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> flux;  // per triangle, q = -a^3/(12 mu) grad p, m^2/s
  Eigen::VectorXd transmissivity;  // per triangle, mean of a_h^3 / (12 mu) over it, m^3/(Pa s)
  std::map<std::string, double> flow_rate;  // per named boundary, outward positive, m^3/s
  Index unknowns = 0;              // free pressure nodes of the linear system
  Index contact_nodes = 0;         // a <= a_min
  Index island_nodes = 0;          // open but not reached from a pressure boundary (dropped)
  Index islands = 0;               // components of open nodes with no pressure boundary
  double contact_fraction = 0;     // contact nodes / all nodes
  double imbalance = 0;            // |sum of boundary flows| / (T_max dp): conservation check
  SolveInfo solve;
};

}  // namespace fracfsi

// The state file of fsi-step (docs/fsi.md): everything a load or time step needs to restart.
//   /            the solid (the HDF5 contract's mesh and fields): displacement, displacement_old,
//                fluid_force, contact results; attributes of /state: step, load, time
//   /fluid       the fluid under the same layout (/fluid/mesh, /fluid/fields: velocity,
//                velocity_old = the BDF2 history, pressure, ...); none under --flow reynolds, whose
//                fracture surfaces are /reynolds (fsi/reynolds_coupling.hpp)
// A first step may start from a plain solid mesh (any solid file, displacement 0) and a fluid mesh.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>

#include "io/h5file.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

struct FsiState {
  Mesh solid, fluid;
  Eigen::MatrixXd displacement;       // n_solid x dim (reference configuration + displacement = current)
  Eigen::MatrixXd fluid_force;        // n_solid x dim, B^T lambda of the last fluid solve (N; N/m in 2D)
  Eigen::MatrixXd velocity, velocity_old;  // n_fluid x dim; empty: fluid at rest, no history
  Eigen::VectorXd pressure;                // n_fluid; empty: none
  int step = 0;
  bool converged = true;  // /state converged: false in STATE_OUT.unconverged.h5 (a failed step's last iterate)
  double load = 0, time = 0, time_step = 0;
  std::map<std::string, double> scene;  // attributes of /scene (surf2solid's layout), carried along
  std::string scene_name;
};

// Reads a state file, or starts one from a solid mesh file (fluid_path then names the fluid mesh;
// it must be given when the file has no /fluid). A state file (one with /fluid or /state) is
// validated like any input: /state with step >= 0 (an integer), time >= 0, time_step >= 0, finite
// load; the point fields displacement, fluid_force and /fluid velocity with exactly dim components;
// and it must be converged (/state converged = 1) unless accept_unconverged. InputError naming the
// file and dataset. need_fluid = false (--flow reynolds): a state or solid file without a fluid and no
// fluid_path leave s.fluid empty.
FsiState read_fsi_state(const std::string& path, const std::string& fluid_path, bool accept_unconverged = false,
                        bool need_fluid = true);

// Writes the mesh parts, the state fields and /state (the tool adds results and provenance);
// displacement = false when another writer (the contact problem's output) wrote it.
void write_fsi_state(h5::File& f, const FsiState& s, bool displacement = true);

}  // namespace fracfsi

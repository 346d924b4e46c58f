#include "fsi/fsi_state.hpp"

#include <optional>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"

namespace fracfsi {

namespace {

Eigen::MatrixXd vector_field(const h5::File& f, const std::string& name, const Mesh& m, const std::string& root = "") {
  const Field fld = read_field(f, name, m, root);
  if (fld.location != Location::Point || fld.components() < m.dim)
    throw InputError(f.where(root + "/fields/" + name) + "expected a point field with " + std::to_string(m.dim) +
                     " components");
  return fld.values.leftCols(m.dim);
}

// The solid's fields, /state and /scene of a state file (or of surf2solid's output).
void read_solid_state(const h5::File& f, FsiState& s) {
  if (has_field(f, "displacement")) s.displacement = vector_field(f, "displacement", s.solid);
  if (has_field(f, "fluid_force")) s.fluid_force = vector_field(f, "fluid_force", s.solid);
  if (f.is_group("/state")) {
    s.step = int(f.attr_double("/state", "step"));
    s.load = f.attr_double("/state", "load");
    s.time = f.attr_double("/state", "time");
    s.time_step = f.attr_double("/state", "time_step");
  }
  if (f.is_group("/scene"))
    for (const auto& a : f.attr_names("/scene")) {
      try {
        s.scene[a] = f.attr_double("/scene", a);
      } catch (const InputError&) {  // the scene's name (a string)
        s.scene_name = f.attr_string("/scene", a);
      }
    }
}

}  // namespace

FsiState read_fsi_state(const std::string& path, const std::string& fluid_path) {
  FsiState s;
  // 1. The solid: a state file, any fracfsi solid file, or (first step) a gmsh mesh.
  const bool h5 = h5::is_hdf5(path);
  std::optional<h5::File> f;
  if (h5) f.emplace(h5::File::open_read(path));
  s.solid = h5 ? read_mesh_h5(*f) : read_mesh(path);
  s.displacement = s.fluid_force = Eigen::MatrixXd::Zero(s.solid.num_points(), s.solid.dim);
  if (h5) read_solid_state(*f, s);
  // 2. The fluid: the state's own, or the first step's --fluid-mesh.
  if (h5 && f->is_group("/fluid/mesh")) {
    if (!fluid_path.empty())
      throw UsageError("option '--fluid-mesh': " + path + " is a state file with its own fluid (/fluid); "
                       "give --fluid-mesh only on the first step");
    s.fluid = read_mesh_h5(*f, "/fluid");
    if (has_field(*f, "velocity", "/fluid")) s.velocity = vector_field(*f, "velocity", s.fluid, "/fluid");
    if (has_field(*f, "velocity_old", "/fluid")) s.velocity_old = vector_field(*f, "velocity_old", s.fluid, "/fluid");
    if (has_field(*f, "pressure", "/fluid")) s.pressure = read_field(*f, "pressure", s.fluid, "/fluid").values.col(0);
  } else {
    if (fluid_path.empty())
      throw UsageError(path + " has no fluid (/fluid): give the fluid mesh with --fluid-mesh on the first step");
    s.fluid = read_mesh(fluid_path);
  }
  if (s.fluid.dim != s.solid.dim)
    throw InputError(path + ": the solid is " + std::to_string(s.solid.dim) + "D, the fluid " +
                     std::to_string(s.fluid.dim) + "D");
  return s;
}

void write_fsi_state(h5::File& f, const FsiState& s, bool displacement) {
  write_mesh(f, s.solid);
  if (displacement) write_field(f, point_field("displacement", s.displacement, "m"));
  write_field(f, point_field("fluid_force", s.fluid_force, "N"));
  write_mesh(f, s.fluid, "/fluid");
  f.make_groups("/state");
  f.set_attr("/state", "step", std::int64_t(s.step));
  f.set_attr("/state", "load", s.load);
  f.set_attr("/state", "time", s.time);
  f.set_attr("/state", "time_step", s.time_step);
  if (!s.scene.empty()) {
    f.make_groups("/scene");
    for (const auto& [k, v] : s.scene) f.set_attr("/scene", k, v);
    if (!s.scene_name.empty()) f.set_attr("/scene", "name", s.scene_name);
  }
}

}  // namespace fracfsi

#include "fsi/fsi_state.hpp"

#include <cmath>
#include <optional>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"

namespace fracfsi {

namespace {

Eigen::MatrixXd vector_field(const h5::File& f, const std::string& name, const Mesh& m, const std::string& root = "") {
  const Field fld = read_field(f, name, m, root);
  if (fld.location != Location::Point || fld.components() != m.dim)
    throw InputError(f.where(root + "/fields/" + name) + "expected a point field with " + std::to_string(m.dim) +
                     " components (the mesh is " + std::to_string(m.dim) + "D), found " +
                     std::to_string(fld.components()));
  return fld.values;
}

// A field a state file must have.
Eigen::MatrixXd required_vector_field(const h5::File& f, const std::string& name, const Mesh& m,
                                      const std::string& root = "") {
  if (!has_field(f, name, root))
    throw InputError(f.where(root + "/fields/" + name) + "missing: a state file holds it (docs/fsi.md)");
  return vector_field(f, name, m, root);
}

double state_attr(const h5::File& f, const std::string& name, double lo, bool integer) {
  if (!f.has_attr("/state", name)) throw InputError(f.where("/state") + "attribute '" + name + "' missing");
  const double v = f.attr_double("/state", name);
  if (!std::isfinite(v) || v < lo || (integer && v != std::floor(v)))
    throw InputError(f.where("/state") + "attribute '" + name + "' = " + std::to_string(v) + " is not " +
                     (integer ? "an integer " : "a number ") + (lo == 0 ? ">= 0" : "(finite)"));
  return v;
}

// The solid's fields, /state and /scene of a state file (or of surf2solid's output).
void read_solid_state(const h5::File& f, FsiState& s, bool state_file) {
  if (state_file) {
    s.displacement = required_vector_field(f, "displacement", s.solid);
    s.fluid_force = required_vector_field(f, "fluid_force", s.solid);
    if (!f.is_group("/state")) throw InputError(f.where("/state") + "missing: a state file records its step there");
    s.step = int(state_attr(f, "step", 0, true));
    s.load = state_attr(f, "load", -HUGE_VAL, false);
    s.time = state_attr(f, "time", 0, false);
    s.time_step = state_attr(f, "time_step", 0, false);
    s.converged = !f.has_attr("/state", "converged") || f.attr_double("/state", "converged") != 0;
  } else {
    if (has_field(f, "displacement")) s.displacement = vector_field(f, "displacement", s.solid);
    if (has_field(f, "fluid_force")) s.fluid_force = vector_field(f, "fluid_force", s.solid);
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

FsiState read_fsi_state(const std::string& path, const std::string& fluid_path, bool accept_unconverged,
                        bool need_fluid) {
  FsiState s;
  // 1. The solid: a state file, any fracfsi solid file, or (first step) a gmsh mesh.
  const bool h5 = h5::is_hdf5(path);
  std::optional<h5::File> f;
  if (h5) f.emplace(h5::File::open_read(path));
  s.solid = h5 ? read_mesh_h5(*f) : read_mesh(path);
  s.displacement = s.fluid_force = Eigen::MatrixXd::Zero(s.solid.num_points(), s.solid.dim);
  const bool state_file = h5 && (f->is_group("/fluid") || f->is_group("/state"));
  if (h5) read_solid_state(*f, s, state_file);
  const std::string tag = ".unconverged.h5";
  const bool unconverged_name = path.size() > tag.size() && path.compare(path.size() - tag.size(), tag.size(), tag) == 0;
  if ((!s.converged || unconverged_name) && !accept_unconverged)
    throw InputError(path + ": the state of a step that did not converge (its last iterate); "
                     "start from the last converged state, or give --accept-unconverged");
  // 2. The fluid: the state's own, or the first step's --fluid-mesh (also after steps without a fluid
  //    mesh: a state of --flow reynolds has no /fluid); none when not needed and not given.
  const bool own_fluid = state_file && f->is_group("/fluid");
  if (own_fluid && !f->is_group("/fluid/mesh"))
    throw InputError(f->where("/fluid/mesh") + "missing: a state file holds its fluid mesh there");
  if (!need_fluid && !own_fluid && fluid_path.empty()) return s;
  if (own_fluid) {
    if (!fluid_path.empty())
      throw UsageError("option '--fluid-mesh': " + path + " is a state file with its own fluid (/fluid); "
                       "give --fluid-mesh only on the first step");
    s.fluid = read_mesh_h5(*f, "/fluid");
    // a step that solved the fluid records it (/state fluid = 1); a --dry history has none
    const bool solved = f->has_attr("/state", "fluid") && f->attr_double("/state", "fluid") != 0;
    if (solved || has_field(*f, "velocity", "/fluid"))
      s.velocity = required_vector_field(*f, "velocity", s.fluid, "/fluid");
    if (has_field(*f, "velocity_old", "/fluid")) s.velocity_old = vector_field(*f, "velocity_old", s.fluid, "/fluid");
    if (has_field(*f, "pressure", "/fluid")) s.pressure = read_field(*f, "pressure", s.fluid, "/fluid").values.col(0);
  } else {
    if (fluid_path.empty())
      throw UsageError(path + " has no fluid (/fluid): give the fluid mesh with --fluid-mesh on the first step "
                       "(or after steps of --flow reynolds)");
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
  if (s.fluid.num_points() > 0) write_mesh(f, s.fluid, "/fluid");  // none under --flow reynolds
  f.make_groups("/state");
  f.set_attr("/state", "step", std::int64_t(s.step));
  f.set_attr("/state", "load", s.load);
  f.set_attr("/state", "time", s.time);
  f.set_attr("/state", "time_step", s.time_step);
  f.set_attr("/state", "converged", std::int64_t(s.converged ? 1 : 0));
  f.set_attr("/state", "fluid", std::int64_t(s.velocity.size() > 0 ? 1 : 0));
  if (!s.scene.empty()) {
    f.make_groups("/scene");
    for (const auto& [k, v] : s.scene) f.set_attr("/scene", k, v);
    if (!s.scene_name.empty()) f.set_attr("/scene", "name", s.scene_name);
  }
}

}  // namespace fracfsi

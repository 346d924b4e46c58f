#include "reynolds/reynolds_output.hpp"

#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "reynolds/surface_chart.hpp"

namespace fracfsi {

namespace {

Field make_field(const std::string& name, Location loc, const Eigen::MatrixXd& v, const std::string& units) {
  Field f = point_field(name, v, units);
  f.location = loc;
  return f;
}

Eigen::VectorXd as_vector(const std::vector<char>& v) {
  Eigen::VectorXd out(Index(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out[Index(i)] = v[i];
  return out;
}

}  // namespace

void write_reynolds_output(h5::File& f, const FractureSurface& s, const ReynoldsSolution& sol,
                           const HydraulicAperture& h, const std::string& root) {
  if (s.mesh.dim == 2) {
    write_mesh(f, s.mesh, root);
  } else {  // a surface in space: its best-fit plane's chart, positions in space as a field
    Eigen::MatrixXd position;
    write_mesh(f, planar_chart(s.mesh, position, f.path()), root);
    write_field(f, make_field("position", Location::Point, position, "m"), root);
  }
  write_field(f, make_field("pressure", Location::Point, sol.pressure, "Pa"), root);
  write_field(f, make_field("aperture", Location::Point, s.aperture, "m"), root);
  write_field(f, make_field("active", Location::Point, as_vector(sol.active), "1"), root);
  write_field(f, make_field("flux", Location::Cell, sol.flux, "m^2/s"), root);
  write_field(f, make_field("transmissivity", Location::Cell, sol.transmissivity, "m^3/(Pa s)"), root);
  write_field(f, make_field("open", Location::Cell, as_vector(sol.open), "1"), root);
  for (const auto& [name, q] : sol.flow_rate) write_result(f, "flow_rate/" + name, {q}, "m^3/s", root);
  write_result(f, "contact_fraction", {sol.contact_fraction}, "1", root);
  write_result(f, "unknowns", {double(sol.unknowns)}, "1", root);
  write_result(f, "islands", {double(sol.islands)}, "1", root);
  write_result(f, "island_nodes", {double(sol.island_nodes)}, "1", root);
  write_result(f, "flow_imbalance", {sol.imbalance}, "1", root);
  write_result(f, "residual", {sol.solve.residual}, "1", root);
  if (h.defined) {
    write_result(f, "hydraulic_aperture", {h.aperture}, "m", root);
    write_result(f, "transmissivity", {h.transmissivity}, "m^3/(Pa s)", root);
    write_result(f, "flow", {h.flow}, "m^3/s", root);
  }
}

}  // namespace fracfsi

#include "reynolds/hydraulic_aperture.hpp"

#include <cmath>

namespace fracfsi {

namespace {

Eigen::Vector3d node_centroid(const Mesh& m, const std::string& name) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const std::vector<Index> nodes = boundary_nodes(m, name);
  for (Index i : nodes) c += m.points.row(i).transpose();
  return nodes.empty() ? c : Eigen::Vector3d(c / double(nodes.size()));
}

}  // namespace

HydraulicAperture hydraulic_aperture(const FractureSurface& s, const ReynoldsParameters& prm,
                                     const ReynoldsBoundaryConditions& bc, const ReynoldsSolution& sol) {
  HydraulicAperture h;
  if (bc.pressure.size() != 2) return h;
  auto hi = bc.pressure.begin(), lo = std::next(hi);
  if (hi->second < lo->second) std::swap(hi, lo);
  if (!(hi->second > lo->second)) return h;
  h.defined = true;
  h.inlet = hi->first;
  h.outlet = lo->first;
  h.pressure_drop = hi->second - lo->second;
  h.flow = -sol.flow_rate.at(h.inlet);
  h.length = (node_centroid(s.mesh, h.inlet) - node_centroid(s.mesh, h.outlet)).norm();
  h.width = boundary_length(s.mesh, h.inlet);
  h.transmissivity = h.flow * h.length / (h.pressure_drop * h.width);
  h.aperture = std::cbrt(12 * prm.viscosity * std::max(h.transmissivity, 0.0));
  return h;
}

}  // namespace fracfsi

// A Reynolds solution in the HDF5 layout (docs/hdf5-layout.md, docs/reynolds.md): the surface
// mesh (a surface in space: in its best-fit plane, reynolds/surface_chart.hpp, with the point field
// position); point fields pressure, aperture, active; cell fields flux, transmissivity, open;
// /results/flow_rate/<boundary>, hydraulic_aperture, contact_fraction, the system's size.
#pragma once

#include "io/h5file.hpp"
#include "reynolds/hydraulic_aperture.hpp"

namespace fracfsi {

// InputError (nothing written) for a network that no single plane charts. `root`: under that group
// (fsi-step --flow reynolds writes /reynolds/mesh, /reynolds/fields/..., /reynolds/results/...).
void write_reynolds_output(h5::File& f, const FractureSurface& s, const ReynoldsSolution& sol,
                           const HydraulicAperture& h, const std::string& root = "");

}  // namespace fracfsi

// Everything solve-contact and fsi-step ask of the solid (app/solid_options.hpp fills it from the
// options): materials per region, loads, contact pairs and the semismooth Newton settings.
#pragma once

#include <vector>

#include "solid/contact_constraints.hpp"
#include "solid/loads.hpp"
#include "solid/material.hpp"
#include "solid/semismooth_newton.hpp"

namespace fracfsi::solid {

struct SolidSetup {
  MaterialMap materials;
  LoadCase loads;
  std::vector<ContactPair> pairs;
  double search_distance = -1;  // m along the normals; -1: half the body size
  NewtonOptions newton;
};

}  // namespace fracfsi::solid

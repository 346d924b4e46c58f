// Axis side names (docs/cli.md, "Side names"): xmin, xmax, ymin, ymax and, in 3D, zmin, zmax name the
// boundary facets on the planes of a mesh's bounding box in every tool, whatever names the mesh's
// writer gave its sides (box-mesh's top is y = max, surf2solid rough3's is z = max).
#pragma once

#include <string>

#include "app/options.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

bool is_axis_side(const std::string& name);
// Every axis side named in the tool's boundary options (--no-slip, --pressure NAME=..., --displace,
// --contact A:B, --src-boundary, ...) that `m` does not carry is added to m.boundaries: the facets
// whose nodes all lie on that plane of the bounding box (to 1e-9 of its size).
void add_axis_sides(Mesh& m, const Options& o);

}  // namespace fracfsi

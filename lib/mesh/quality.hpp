// Element measures and shape quality (minimum corner scaled Jacobian, 1 for the ideal shape,
// <= 0 for inverted or degenerate cells), used by validation and fracfsi-info.
#pragma once

#include "mesh/mesh.hpp"

namespace fracfsi {

double cell_measure(const Mesh& m, const CellBlock& b, Index row);        // length/area/volume
double cell_quality(const Mesh& m, const CellBlock& b, Index row);        // min scaled Jacobian
double cell_diameter(const Mesh& m, const CellBlock& b, Index row);       // longest vertex distance

struct QualityStats {
  double min_measure = 0, max_measure = 0, total_measure = 0;
  double min_quality = 0, max_quality = 0;
  double min_h = 0, max_h = 0;
  Index count = 0;
};
QualityStats quality_stats(const Mesh& m, const CellBlock& b);

}  // namespace fracfsi

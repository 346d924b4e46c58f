// A named field on a mesh: values per point or per cell, with units (docs/hdf5-layout.md, /fields).
#pragma once

#include <Eigen/Core>
#include <string>

namespace fracfsi {

enum class Location { Point, Cell };

struct Field {
  std::string name;
  Location location = Location::Point;
  std::string units = "1";
  // rows = number of points (or cells), cols = number of components
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> values;
  int components() const { return static_cast<int>(values.cols()); }
};

// A point field of nodal values (rows = points).
inline Field point_field(const std::string& name, const Eigen::MatrixXd& v, const std::string& units) {
  Field f;
  f.name = name;
  f.location = Location::Point;
  f.units = units;
  f.values = v;
  return f;
}

}  // namespace fracfsi

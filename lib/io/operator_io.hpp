// Sparse operators in the HDF5 contract: /operators/<name>/{data,indices,indptr} (CSR) with
// attributes shape, row_space, col_space; scipy.sparse.csr_matrix loads them directly.
#pragma once

#include <Eigen/Sparse>
#include <map>
#include <string>

#include "io/h5file.hpp"

namespace fracfsi {

using CsrMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, std::int64_t>;

struct OperatorInfo {
  std::string row_space;  // e.g. "fluid.h5:P1/Q1:all nodes"
  std::string col_space;
  std::map<std::string, std::string> text;    // extra string attributes
  std::map<std::string, double> numbers;      // extra numeric attributes
};

void write_operator(h5::File& f, const std::string& name, const CsrMatrix& A, const OperatorInfo& info);
CsrMatrix read_operator(const h5::File& f, const std::string& name);   // validated CSR
std::vector<std::string> operator_names(const h5::File& f);

// /results/<name>: small result vectors or scalars with units (forces, flow rates, histories).
// ROOT/results/NAME with attribute units (root: see mesh_io.hpp).
void write_result(h5::File& f, const std::string& name, const std::vector<double>& v, const std::string& units,
                  const std::string& root = "");

}  // namespace fracfsi

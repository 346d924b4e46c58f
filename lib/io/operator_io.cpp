#include "io/operator_io.hpp"

#include <cmath>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

void write_operator(h5::File& f, const std::string& name, const CsrMatrix& A0, const OperatorInfo& info) {
  CsrMatrix A = A0;
  A.makeCompressed();
  const std::string g = "/operators/" + name;
  for (Index k = 0; k < A.nonZeros(); ++k)
    if (!std::isfinite(A.valuePtr()[k])) throw SolverError("operator '" + name + "' holds NaN or Inf; refusing to write it");
  f.write(g + "/data", A.valuePtr(), A.nonZeros(), 0);
  f.write(g + "/indices", A.innerIndexPtr(), A.nonZeros(), 0);
  f.write(g + "/indptr", A.outerIndexPtr(), A.rows() + 1, 0);
  f.set_attr(g, "shape", std::vector<std::int64_t>{A.rows(), A.cols()});
  f.set_attr(g, "format", std::string("csr"));
  f.set_attr(g, "row_space", info.row_space);
  f.set_attr(g, "col_space", info.col_space);
  for (const auto& [k, v] : info.text) f.set_attr(g, k, v);
  for (const auto& [k, v] : info.numbers) f.set_attr(g, k, v);
}

CsrMatrix read_operator(const h5::File& f, const std::string& name) {
  const std::string g = "/operators/" + name;
  if (!f.is_group(g)) throw InputError(f.where(g) + "no such operator");
  auto shape = f.attr_ints(g, "shape");
  if (shape.size() != 2 || shape[0] < 0 || shape[1] < 0) throw InputError(f.where(g) + "attribute 'shape' must be two non-negative integers");
  auto data = f.read_double(g + "/data");
  auto ind = f.read_int(g + "/indices");
  auto ptr = f.read_int(g + "/indptr");
  if (ptr.size() != size_t(shape[0] + 1) || ind.size() != data.size() || ptr.front() != 0 ||
      ptr.back() != std::int64_t(data.size()))
    throw InputError(f.where(g) + "inconsistent CSR arrays (indptr must have rows+1 entries ending at nnz)");
  for (size_t r = 0; r + 1 < ptr.size(); ++r)
    if (ptr[r] > ptr[r + 1]) throw InputError(f.where(g + "/indptr") + "not monotone");
  for (auto c : ind)
    if (c < 0 || c >= shape[1]) throw InputError(f.where(g + "/indices") + "column index out of range");
  for (double v : data)
    if (!std::isfinite(v)) throw InputError(f.where(g + "/data") + "contains NaN or Inf");
  CsrMatrix A(shape[0], shape[1]);
  std::vector<Eigen::Triplet<double, std::int64_t>> t;
  t.reserve(data.size());
  for (std::int64_t r = 0; r < shape[0]; ++r)
    for (auto k = ptr[r]; k < ptr[r + 1]; ++k) t.emplace_back(r, ind[k], data[k]);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

std::vector<std::string> operator_names(const h5::File& f) { return f.children("/operators"); }

void write_result(h5::File& f, const std::string& name, const std::vector<double>& v0, const std::string& units,
                  const std::string& root) {
  std::vector<double> v = v0;
  if (f.parallel()) mpi_broadcast(v);  // rank 0's: timings differ by rank (docs/scale.md)
  for (double x : v)
    if (!std::isfinite(x)) throw SolverError("result '" + name + "' is NaN or Inf; refusing to write it");
  const std::string ds = root + "/results/" + name;
  f.write(ds, v);
  f.set_attr(ds, "units", units);
}

}  // namespace fracfsi

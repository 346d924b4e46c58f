#include "io/describe.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>

#include "base/error.hpp"
#include "base/format.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "mesh/quality.hpp"

namespace fracfsi {

namespace {

std::string num(double v) { return format_number(v, 6); }

void describe_mesh(std::ostringstream& o, const Mesh& m) {
  o << "Mesh: " << m.dim << "D, " << m.num_points() << " points, " << m.num_cells() << " cells, " << m.num_facets()
    << " boundary facets";
  if (!m.constraints.empty()) o << ", " << m.constraints.size() << " hanging-node constraints";
  o << "\n";
  Eigen::Vector3d lo = m.points.colwise().minCoeff().transpose(), hi = m.points.colwise().maxCoeff().transpose();
  o << "  bounding box: [" << num(lo.x()) << ", " << num(hi.x()) << "] x [" << num(lo.y()) << ", " << num(hi.y())
    << "]";
  if (m.dim == 3) o << " x [" << num(lo.z()) << ", " << num(hi.z()) << "]";
  o << " m\n";
  for (const auto& b : m.cells) {
    auto s = quality_stats(m, b);
    o << "  " << cell_type_name(b.type) << ": " << b.size() << " cells, measure total " << num(s.total_measure)
      << " range [" << num(s.min_measure) << ", " << num(s.max_measure) << "], diameter h [" << num(s.min_h) << ", "
      << num(s.max_h) << "], quality (min scaled Jacobian) [" << num(s.min_quality) << ", " << num(s.max_quality)
      << "]\n";
  }
  for (const auto& b : m.facets) o << "  facets " << cell_type_name(b.type) << ": " << b.size() << "\n";
  o << "Regions (" << m.regions.size() << "):\n";
  for (const auto& [name, ids] : m.regions) {
    double vol = 0;
    for (Index c : ids) {
      auto [blk, row] = m.locate_cell(c);
      vol += cell_measure(m, m.cells[blk], row);
    }
    o << "  " << name << ": " << ids.size() << " cells, measure " << num(vol) << "\n";
  }
  o << "Boundaries (" << m.boundaries.size() << "):\n";
  for (const auto& [name, ids] : m.boundaries) {
    double area = 0;
    for (Index f : ids) {
      auto [blk, row] = m.locate_facet(f);
      area += std::abs(cell_measure(m, m.facets[blk], row));
    }
    o << "  " << name << ": " << ids.size() << " facets, measure " << num(area) << "\n";
  }
}

}  // namespace

std::string describe_file(const std::string& path) {
  std::ostringstream o;
  o << "File: " << path << "\n";
  if (!h5::is_hdf5(path)) {
    describe_mesh(o, read_mesh(path));
    return o.str();
  }
  auto f = h5::File::open_read(path);
  std::unique_ptr<Mesh> mesh;
  if (f.is_group("/mesh")) {
    mesh = std::make_unique<Mesh>(read_mesh_h5(f));
    describe_mesh(o, *mesh);
  }
  auto fields = f.children("/fields");
  if (!fields.empty()) {
    o << "Fields (" << fields.size() << "):\n";
    for (const auto& name : fields) {
      const std::string ds = "/fields/" + name;
      std::int64_t rows, cols;
      auto v = f.read_double(ds, rows, cols);
      double lo = v.empty() ? 0 : *std::min_element(v.begin(), v.end());
      double hi = v.empty() ? 0 : *std::max_element(v.begin(), v.end());
      o << "  " << name << ": " << (f.has_attr(ds, "location") ? f.attr_string(ds, "location") : "point") << ", "
        << cols << " component" << (cols == 1 ? "" : "s") << ", " << rows << " values, units "
        << (f.has_attr(ds, "units") ? f.attr_string(ds, "units") : "?") << ", range [" << num(lo) << ", " << num(hi)
        << "]\n";
    }
  }
  auto ops = operator_names(f);
  if (!ops.empty()) {
    o << "Operators (" << ops.size() << "):\n";
    for (const auto& name : ops) {
      CsrMatrix A = read_operator(f, name);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (Index r = 0; r < A.rows(); ++r) {
        double s = 0;
        for (CsrMatrix::InnerIterator it(A, r); it; ++it) s += it.value();
        lo = std::min(lo, s), hi = std::max(hi, s);
      }
      const std::string g = "/operators/" + name;
      o << "  " << name << ": " << A.rows() << " x " << A.cols() << ", nnz " << A.nonZeros() << ", row sums ["
        << num(A.rows() ? lo : 0) << ", " << num(A.rows() ? hi : 0) << "]";
      if (f.has_attr(g, "row_space")) o << ", rows: " << f.attr_string(g, "row_space");
      if (f.has_attr(g, "col_space")) o << ", cols: " << f.attr_string(g, "col_space");
      o << "\n";
    }
  }
  std::vector<std::string> results;
  std::function<void(const std::string&)> walk = [&](const std::string& g) {
    for (const auto& c : f.children(g)) {
      const std::string p = g + "/" + c;
      if (f.is_group(p)) walk(p); else results.push_back(p);
    }
  };
  walk("/results");
  if (!results.empty()) {
    o << "Results (" << results.size() << "):\n";
    for (const auto& p : results) {
      auto v = f.is_float(p) ? f.read_double(p) : std::vector<double>{};
      o << "  " << p.substr(9) << " = [";
      for (size_t k = 0; k < std::min<size_t>(v.size(), 6); ++k) o << (k ? ", " : "") << num(v[k]);
      if (v.size() > 6) o << ", ... (" << v.size() << " values)";
      o << "]" << (f.has_attr(p, "units") ? " " + f.attr_string(p, "units") : "") << "\n";
    }
  }
  o << "Provenance:\n";
  for (const auto& a : f.attr_names("/")) {
    if (a == "history" || a == "inputs" || a == "inputs_sha256" || a == "model_decisions") continue;
    std::string v;
    try {
      v = f.attr_string("/", a);
    } catch (const InputError&) {
      try {
        v = std::to_string(f.attr_ints("/", a).at(0));
      } catch (const InputError&) {
        v = num(f.attr_double("/", a));
      }
    }
    o << "  " << a << ": " << v << "\n";
  }
  if (f.has_attr("/", "history")) {
    o << "  history:\n";
    std::istringstream h(f.attr_string("/", "history"));
    for (std::string line; std::getline(h, line);) o << "    " << line << "\n";
  }
  return o.str();
}

}  // namespace fracfsi

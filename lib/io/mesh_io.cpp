#include "io/mesh_io.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "io/gmsh_reader.hpp"
#include "io/temp_files.hpp"
#include "mesh/validate.hpp"

namespace fracfsi {

namespace {

// Per-entity tag for XDMF viewers: index of the first named set (sorted by name) holding it, -1 if none.
std::vector<std::int64_t> first_set_tag(const std::map<std::string, std::vector<Index>>& sets, Index n) {
  std::vector<std::int64_t> tag(size_t(n), -1);
  std::int64_t k = 0;
  for (const auto& [name, ids] : sets) {
    for (Index id : ids)
      if (id >= 0 && id < n && tag[size_t(id)] < 0) tag[size_t(id)] = k;
    ++k;
  }
  return tag;
}

void write_blocks(h5::File& f, const std::string& group, const std::vector<CellBlock>& blocks,
                  const std::vector<std::int64_t>& tag, const char* tag_name) {
  Index offset = 0;
  for (const auto& b : blocks) {
    const std::string g = group + "/" + cell_type_name(b.type);
    f.write(g + "/connectivity", b.conn.data(), b.conn.rows(), b.conn.cols());
    f.set_attr(g, "offset", std::int64_t(offset));
    f.write(g + "/" + tag_name, tag.data() + offset, b.size(), 0);
    offset += b.size();
  }
}

void write_sets(h5::File& f, const std::string& group, const std::map<std::string, std::vector<Index>>& sets) {
  f.make_groups(group);
  std::vector<std::string> names;
  for (const auto& [name, ids] : sets) {
    f.write(group + "/" + name, ids.data(), Index(ids.size()), 0);
    names.push_back(name);
  }
  f.set_attr(group, "names", names);
}

std::vector<CellBlock> read_blocks(const h5::File& f, const std::string& group) {
  std::vector<std::pair<std::int64_t, CellBlock>> blocks;
  for (const auto& name : f.children(group)) {
    CellBlock b;
    if (!cell_type_from_name(name, b.type))
      throw InputError(f.where(group + "/" + name) + "unknown cell type (expected triangle, quadrilateral, "
                       "tetrahedron, hexahedron, line, vertex)");
    const std::string ds = group + "/" + name + "/connectivity";
    std::int64_t rows, cols;
    auto c = f.read_int(ds, rows, cols);
    if (f.shape(ds).size() != 2 || cols != nodes_per_cell(b.type))
      throw InputError(f.where(ds) + "wrong shape, expected (n, " + std::to_string(nodes_per_cell(b.type)) + ")");
    b.conn = Eigen::Map<Connectivity>(c.data(), rows, cols);
    std::int64_t off = f.has_attr(group + "/" + name, "offset")
                           ? std::int64_t(f.attr_double(group + "/" + name, "offset")) : 0;
    blocks.push_back({off, std::move(b)});
  }
  std::stable_sort(blocks.begin(), blocks.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<CellBlock> out;
  for (auto& [off, b] : blocks) out.push_back(std::move(b));
  return out;
}

std::map<std::string, std::vector<Index>> read_sets(const h5::File& f, const std::string& group) {
  std::map<std::string, std::vector<Index>> sets;
  for (const auto& name : f.children(group)) sets[name] = f.read_int(group + "/" + name);
  return sets;
}

}  // namespace

void write_mesh(h5::File& f, const Mesh& m, const std::string& root) {
  // The writer applies the reader's checks (issue 16): no file that read_mesh would refuse. The
  // message names the final output, not its temporary (OUT.h5.tmp.HOST.PID).
  validate_mesh(m, final_output_name(f.path()) + " (not written)");
  const std::string g = root + "/mesh";
  f.make_groups(g);
  f.set_attr(g, "dim", std::int64_t(m.dim));
  f.write(g + "/points", m.points.data(), m.points.rows(), 3);
  write_blocks(f, g + "/cells", m.cells, first_set_tag(m.regions, m.num_cells()), "region");
  if (!m.facets.empty())
    write_blocks(f, g + "/facets", m.facets, first_set_tag(m.boundaries, m.num_facets()), "boundary");
  write_sets(f, g + "/regions", m.regions);
  write_sets(f, g + "/boundaries", m.boundaries);
  if (!m.constraints.empty()) {
    std::vector<std::int64_t> node, offsets{0}, masters;
    std::vector<double> weights;
    for (const auto& c : m.constraints) {
      node.push_back(c.node);
      masters.insert(masters.end(), c.masters.begin(), c.masters.end());
      weights.insert(weights.end(), c.weights.begin(), c.weights.end());
      offsets.push_back(std::int64_t(masters.size()));
    }
    f.write(g + "/constraints/node", node);
    f.write(g + "/constraints/offsets", offsets);
    f.write(g + "/constraints/masters", masters);
    f.write(g + "/constraints/weights", weights);
  }
}

Mesh read_mesh_h5(const h5::File& f, const std::string& root) {
  const std::string g = root + "/mesh";
  if (!f.is_group(g)) throw InputError(f.where(g) + "missing group (not a fracfsi mesh file)");
  Mesh m;
  if (!f.has_attr(g, "dim")) throw InputError(f.where(g) + "missing attribute 'dim'");
  m.dim = int(f.attr_double(g, "dim"));
  std::int64_t rows, cols;
  if (!f.is_float(g + "/points")) throw InputError(f.where(g + "/points") + "wrong dtype, expected float64");
  auto p = f.read_double(g + "/points", rows, cols);
  if (f.shape(g + "/points").size() != 2 || cols != 3)
    throw InputError(f.where(g + "/points") + "wrong shape, expected (N, 3)");
  m.points = Eigen::Map<Points>(p.data(), rows, 3);
  if (!f.is_group(g + "/cells")) throw InputError(f.where(g + "/cells") + "missing group");
  m.cells = read_blocks(f, g + "/cells");
  if (f.is_group(g + "/facets")) m.facets = read_blocks(f, g + "/facets");
  if (f.is_group(g + "/regions")) m.regions = read_sets(f, g + "/regions");
  if (f.is_group(g + "/boundaries")) m.boundaries = read_sets(f, g + "/boundaries");
  if (f.is_group(g + "/constraints")) {
    auto node = f.read_int(g + "/constraints/node"), off = f.read_int(g + "/constraints/offsets");
    auto mas = f.read_int(g + "/constraints/masters");
    auto w = f.read_double(g + "/constraints/weights");
    if (off.size() != node.size() + 1 || mas.size() != w.size() || (off.size() && off.back() != std::int64_t(mas.size())))
      throw InputError(f.where(g + "/constraints") + "inconsistent sizes of node/offsets/masters/weights");
    for (size_t k = 0; k < node.size(); ++k) {
      if (off[k] < 0 || off[k] > off[k + 1]) throw InputError(f.where(g + "/constraints/offsets") + "not monotone");
      NodeConstraint c;
      c.node = node[k];
      c.masters.assign(mas.begin() + off[k], mas.begin() + off[k + 1]);
      c.weights.assign(w.begin() + off[k], w.begin() + off[k + 1]);
      m.constraints.push_back(std::move(c));
    }
  }
  validate_mesh(m, f.path());
  return m;
}

Mesh read_mesh(const std::string& path) {
  if (h5::is_hdf5(path)) return read_mesh_h5(h5::File::open_read(path));
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext == ".msh") {
    Mesh m = read_gmsh(path);
    validate_mesh(m, path);
    return m;
  }
  if (ext == ".h5" || ext == ".hdf5") return read_mesh_h5(h5::File::open_read(path));  // gives the right error
  throw InputError(path + ": unknown mesh format (expected a fracfsi .h5 or a gmsh .msh file; "
                   "convert others with `meshio convert IN OUT.msh`)");
}

void write_field(h5::File& f, const Field& fld, const std::string& root) {
  for (Index r = 0; r < fld.values.rows(); ++r)
    for (Index c = 0; c < fld.values.cols(); ++c)
      if (!std::isfinite(fld.values(r, c)))
        throw SolverError("field '" + fld.name + "' holds a non-finite value (NaN or Inf) at row " + std::to_string(r) +
                          "; refusing to write it");
  const std::string ds = root + "/fields/" + fld.name;
  f.write(ds, fld.values.data(), fld.values.rows(), fld.values.cols() == 1 ? 0 : fld.values.cols());
  f.set_attr(ds, "location", std::string(fld.location == Location::Point ? "point" : "cell"));
  f.set_attr(ds, "units", fld.units);
  f.set_attr(ds, "components", std::int64_t(fld.values.cols()));
}

std::vector<std::string> field_names(const h5::File& f, const std::string& root) {
  return f.is_group(root + "/fields") ? f.children(root + "/fields") : std::vector<std::string>{};
}

bool has_field(const h5::File& f, const std::string& name, const std::string& root) {
  const auto names = field_names(f, root);
  return std::find(names.begin(), names.end(), name) != names.end();
}

Field read_field(const h5::File& f, const std::string& name, const Mesh& m, const std::string& root) {
  const std::string ds = root + "/fields/" + name;
  if (!f.exists(ds)) {
    std::string known;
    for (const auto& n : field_names(f, root)) known += (known.empty() ? "" : ", ") + n;
    throw InputError(f.where(ds) + "no such field (fields: " + (known.empty() ? "none" : known) + ")");
  }
  if (!f.is_float(ds)) throw InputError(f.where(ds) + "wrong dtype, expected float64");
  Field fld;
  fld.name = name;
  std::int64_t rows, cols;
  auto v = f.read_double(ds, rows, cols);
  fld.values = Eigen::Map<decltype(fld.values)>(v.data(), rows, cols);
  const std::string loc = f.has_attr(ds, "location") ? f.attr_string(ds, "location") : "point";
  if (loc != "point" && loc != "cell") throw InputError(f.where(ds) + "attribute 'location' must be point or cell");
  fld.location = loc == "point" ? Location::Point : Location::Cell;
  fld.units = f.has_attr(ds, "units") ? f.attr_string(ds, "units") : "1";
  const Index want = fld.location == Location::Point ? m.num_points() : m.num_cells();
  if (rows != want)
    throw InputError(f.where(ds) + "wrong shape, expected " + std::to_string(want) + " rows (one per " + loc +
                     "), found " + std::to_string(rows));
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(f.where(ds) + "contains NaN or Inf");
  return fld;
}

}  // namespace fracfsi

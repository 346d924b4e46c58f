#include "io/xdmf_writer.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/error.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

namespace {

const char* xdmf_topology(const std::string& type) {
  if (type == "triangle") return "Triangle";
  if (type == "quadrilateral") return "Quadrilateral";
  if (type == "tetrahedron") return "Tetrahedron";
  if (type == "hexahedron") return "Hexahedron";
  if (type == "line") return "Polyline";
  return "Polyvertex";
}

std::string dims_of(const std::vector<std::int64_t>& s) {
  std::string out;
  for (auto d : s) out += (out.empty() ? "" : " ") + std::to_string(d);
  return out;
}

std::string item(const h5::File& f, const std::string& h5name, const std::string& ds) {
  const bool fl = f.is_float(ds);
  std::ostringstream o;
  o << "<DataItem Dimensions=\"" << dims_of(f.shape(ds)) << "\" NumberType=\"" << (fl ? "Float" : "Int")
    << "\" Precision=\"8\" Format=\"HDF\">" << h5name << ":" << ds << "</DataItem>";
  return o.str();
}

// Rows [start, start+count) of a dataset (cell fields of one block of a mixed mesh).
std::string slab(const h5::File& f, const std::string& h5name, const std::string& ds, std::int64_t start,
                 std::int64_t count) {
  auto s = f.shape(ds);
  const std::int64_t cols = s.size() > 1 ? s[1] : 0;
  std::ostringstream o;
  o << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count << (cols ? " " + std::to_string(cols) : "")
    << "\" Type=\"HyperSlab\"><DataItem Dimensions=\"3 " << s.size() << "\" Format=\"XML\">" << start
    << (cols ? " 0" : "") << " 1" << (cols ? " 1" : "") << " " << count << (cols ? " " + std::to_string(cols) : "")
    << "</DataItem>" << item(f, h5name, ds) << "</DataItem>";
  return o.str();
}

std::string attribute_type(std::int64_t comps) {
  switch (comps) {
    case 1: return "Scalar";
    case 3: return "Vector";
    case 6: return "Tensor6";
    case 9: return "Tensor";
    default: return "Matrix";
  }
}

// One Uniform grid per block of `group` (ROOT/mesh/cells or ROOT/mesh/facets); `with_fields` adds ROOT/fields.
std::string grids(const h5::File& f, const std::string& h5name, const std::string& root, const std::string& group,
                  const char* tag, bool with_fields, const std::string& indent) {
  std::ostringstream o;
  auto blocks = f.children(group);
  std::vector<std::string> fields;
  if (with_fields && f.is_group(root + "/fields")) fields = f.children(root + "/fields");
  const bool single = blocks.size() == 1;
  for (const auto& b : blocks) {
    const std::string g = group + "/" + b;
    const std::string conn = g + "/connectivity";
    auto shape = f.shape(conn);
    const std::int64_t n = shape[0], off = f.has_attr(g, "offset") ? std::int64_t(f.attr_double(g, "offset")) : 0;
    o << indent << "<Grid Name=\"" << b << "\" GridType=\"Uniform\">\n"
      << indent << "  <Topology TopologyType=\"" << xdmf_topology(b) << "\" NumberOfElements=\"" << n << "\""
      << (b == "line" ? " NodesPerElement=\"2\"" : "") << ">" << item(f, h5name, conn) << "</Topology>\n"
      << indent << "  <Geometry GeometryType=\"XYZ\">" << item(f, h5name, root + "/mesh/points") << "</Geometry>\n";
    if (f.exists(g + "/" + tag))
      o << indent << "  <Attribute Name=\"" << tag << "\" AttributeType=\"Scalar\" Center=\"Cell\">"
        << item(f, h5name, g + "/" + tag) << "</Attribute>\n";
    for (const auto& name : fields) {
      const std::string ds = root + "/fields/" + name;
      auto s = f.shape(ds);
      const std::int64_t comps = s.size() > 1 ? s[1] : 1;
      const bool cell = f.has_attr(ds, "location") && f.attr_string(ds, "location") == "cell";
      o << indent << "  <Attribute Name=\"" << name << "\" AttributeType=\"" << attribute_type(comps)
        << "\" Center=\"" << (cell ? "Cell" : "Node") << "\">"
        << (cell && !single ? slab(f, h5name, ds, off, n) : item(f, h5name, ds)) << "</Attribute>\n";
    }
    o << indent << "</Grid>\n";
  }
  return o.str();
}

std::string domain_grid(const h5::File& f, const std::string& h5name, const std::string& root,
                        const std::string& group, const char* tag, bool with_fields, const std::string& indent) {
  if (f.children(group).size() == 1) return grids(f, h5name, root, group, tag, with_fields, indent);
  return indent + "<Grid Name=\"mesh\" GridType=\"Collection\" CollectionType=\"Spatial\">\n" +
         grids(f, h5name, root, group, tag, with_fields, indent + "  ") + indent + "</Grid>\n";
}

std::string basename(const std::string& p) {
  auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw InputError(path + ": cannot write XDMF sidecar");
}

const char* kHead = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
const char* kTail = "  </Domain>\n</Xdmf>\n";

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  auto dot = h5_path.find_last_of('.');
  auto slash = h5_path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return h5_path + ".xdmf";
  return h5_path.substr(0, dot) + ".xdmf";
}

std::string xdmf_boundaries_path_for(const std::string& h5_path) {
  const std::string x = xdmf_path_for(h5_path);
  return x.substr(0, x.size() - 5) + "_boundaries.xdmf";
}

std::vector<std::string> write_xdmf(const h5::File& f, const std::string& h5_name, const std::string& cells_path,
                                    const std::string& facets_path, const std::string& root) {
  std::vector<std::string> written;
  if (!f.is_group(root + "/mesh/cells")) return written;
  const std::string ref = basename(h5_name);
  write_text(cells_path, kHead + domain_grid(f, ref, root, root + "/mesh/cells", "region", true, "    ") + kTail);
  written.push_back(cells_path);
  if (!facets_path.empty() && f.is_group(root + "/mesh/facets") && !f.children(root + "/mesh/facets").empty()) {
    write_text(facets_path, kHead + domain_grid(f, ref, root, root + "/mesh/facets", "boundary", false, "    ") + kTail);
    written.push_back(facets_path);
  }
  return written;
}

void write_xdmf_series(const std::vector<std::pair<double, std::string>>& steps, const std::string& xdmf_path,
                       const std::string& root) {
  std::ostringstream o;
  o << kHead << "    <Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [t, path] : steps) {
    auto f = h5::File::open_read(path);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", t);
    std::string g = domain_grid(f, basename(path), root, root + "/mesh/cells", "region", true, "      ");
    // the time of a step goes inside its (outermost) grid
    auto close = g.find(">\n");
    g.insert(close + 2, std::string("        <Time Value=\"") + buf + "\"/>\n");
    o << g;
  }
  o << "    </Grid>\n" << kTail;
  write_text(xdmf_path, o.str());
}

}  // namespace fracfsi

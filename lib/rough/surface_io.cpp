#include "rough/surface_io.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "mesh/box.hpp"

namespace fracfsi::rough {

// ------------------------------------------------------------------------------------------------
// synth-fracture side

void write_surface_pair(h5::File& f, const SynthParams& p, const SurfacePairGrid& g, const PairStats& st) {
  BoxSpec spec;
  spec.dim = 2;
  spec.hi = {p.lx, p.ly, 0};
  spec.n = {g.nx - 1, g.ny - 1, 1};
  Mesh m = make_box(spec);  // node i + nx j at (i dx, j dy): the grid order of g
  write_mesh(f, m);
  auto field = [&](const std::string& name, const std::vector<double>& v) {
    Field fl;
    fl.name = name;
    fl.units = "m";
    fl.values = Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
    write_field(f, fl);
  };
  field("upper", g.upper);
  field("lower", g.lower);
  field("aperture", clipped_aperture(g));
  write_result(f, "std_upper", {st.std_upper}, "m");
  write_result(f, "std_lower", {st.std_lower}, "m");
  write_result(f, "mean_aperture", {st.mean_aperture}, "m");
  write_result(f, "mean_aperture_unclipped", {st.mean_aperture_unclipped}, "m");
  write_result(f, "contact_fraction", {st.contact_fraction}, "1");
  write_result(f, "clipped_mean_overlap", {st.clipped_mean_overlap}, "m");
  const std::string s = "/surface";
  f.make_groups(s);
  f.set_attr(s, "method", std::string("spectral synthesis, random phases, deterministic amplitudes ~ q_e^-(4-D) "
                                      "(Glover et al. 1998); lower phases psi = phi_u + (1-gamma) wrap(phi_l - phi_u)"));
  f.set_attr(s, "matching_function", std::string("raised cosine in wavelength: gamma = 0 below LM-LT/2, 1 above LM+LT/2, "
                                                 "(1-cos(pi (lambda-LM+LT/2)/LT))/2 between"));
  f.set_attr(s, "size", std::vector<double>{p.lx, p.ly});
  f.set_attr(s, "grid", std::vector<std::int64_t>{p.nx, p.ny});
  f.set_attr(s, "spacing", std::vector<double>{g.dx, g.dy});
  f.set_attr(s, "period", std::vector<double>{g.nx * g.dx, g.ny * g.dy});
  f.set_attr(s, "fractal_dimension", p.fractal_dimension);
  f.set_attr(s, "anisotropy", p.anisotropy);
  f.set_attr(s, "roughness_std", p.roughness_std);
  f.set_attr(s, "transition_length", p.transition_length);
  f.set_attr(s, "mismatch_length", p.mismatch_length);
  f.set_attr(s, "mean_aperture", p.mean_aperture);
  f.set_attr(s, "seed", std::to_string(p.seed));
  f.set_attr(s, "lower_seed", std::to_string(p.lower_seed ? p.lower_seed : p.seed));
  f.set_attr(s, "lower_stream_seed", std::to_string(derived_lower_seed(p.lower_seed ? p.lower_seed : p.seed)));
}

std::string clipping_note(const PairStats& st) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "clipped at 0 where the surfaces overlap: %.3g%% of the nodes in contact, mean overlap removed %.3g m "
                "(mean aperture %.4g m clipped, %.4g m unclipped)",
                100 * st.contact_fraction, st.clipped_mean_overlap, st.mean_aperture, st.mean_aperture_unclipped);
  return buf;
}

std::string pair_summary(const std::string& path, const SurfacePairGrid& g, const PairStats& st) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "wrote %s: %dx%d surface pair, std %.4g/%.4g m, mean aperture %.4g m, contact %.3g%%",
                path.c_str(), g.nx, g.ny, st.std_upper, st.std_lower, st.mean_aperture, 100 * st.contact_fraction);
  return buf;
}

// ------------------------------------------------------------------------------------------------
// surface inputs

namespace {

std::string lower_ext(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (auto& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Rows of numbers; every row must have the same count (3 or 4 accepted by the callers).
std::vector<std::vector<double>> read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::vector<std::vector<double>> rows;
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    for (auto& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    const char* s = line.c_str();
    while (*s == ' ') ++s;
    if (*s == 0 || *s == '#') continue;
    std::vector<double> row;
    char* end = nullptr;
    while (*s) {
      const double v = std::strtod(s, &end);
      if (end == s) break;
      row.push_back(v);
      s = end;
      while (*s == ' ') ++s;
    }
    if (row.empty() && rows.empty()) continue;  // header
    if (*s != 0) throw InputError(path + ": line " + std::to_string(lineno) + ": expected numbers, got '" + line + "'");
    if (!rows.empty() && row.size() != rows.front().size())
      throw InputError(path + ": line " + std::to_string(lineno) + ": expected " + std::to_string(rows.front().size()) +
                       " numbers, got " + std::to_string(row.size()));
    for (double v : row)
      if (!std::isfinite(v)) throw InputError(path + ": line " + std::to_string(lineno) + ": non-finite number");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path + ": no data lines");
  return rows;
}

struct TriSurface {
  std::vector<std::array<double, 3>> pts;
  std::vector<std::array<long, 3>> tris;
};

TriSurface read_stl(const std::string& path) {
  const std::string data = slurp(path);
  TriSurface s;
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * n) {  // binary
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* r = data.data() + 84 + 50ull * t + 12;
        std::array<long, 3> tri;
        for (int v = 0; v < 3; ++v) {
          float xyz[3];
          std::memcpy(xyz, r + 12 * v, 12);
          s.pts.push_back({xyz[0], xyz[1], xyz[2]});
          tri[v] = long(s.pts.size() - 1);
        }
        s.tris.push_back(tri);
      }
      return s;
    }
  }
  std::istringstream in(data);
  std::string word;
  std::vector<long> cur;
  while (in >> word) {
    if (word == "vertex") {
      std::array<double, 3> p;
      if (!(in >> p[0] >> p[1] >> p[2])) throw InputError(path + ": malformed 'vertex' line");
      s.pts.push_back(p);
      cur.push_back(long(s.pts.size() - 1));
    } else if (word == "endfacet") {
      if (cur.size() != 3) throw InputError(path + ": facet without 3 vertices");
      s.tris.push_back({cur[0], cur[1], cur[2]});
      cur.clear();
    }
  }
  if (s.tris.empty()) throw InputError(path + ": no facets (not an STL file?)");
  return s;
}

// PLY: ASCII or binary little-endian, vertex x/y/z of any numeric type, faces as index lists.
TriSurface read_ply(const std::string& path) {
  const std::string data = slurp(path);
  if (data.compare(0, 3, "ply") != 0) throw InputError(path + ": not a PLY file (no 'ply' magic)");
  const auto hend = data.find("end_header");
  if (hend == std::string::npos) throw InputError(path + ": PLY header without end_header");
  std::size_t body = data.find('\n', hend);
  if (body == std::string::npos) throw InputError(path + ": PLY file ends after its header");
  ++body;
  std::istringstream hdr(data.substr(0, hend));
  struct Prop {
    std::string name, type, count_type;
    bool list = false;
  };
  struct Elem {
    std::string name;
    long count = 0;
    std::vector<Prop> props;
  };
  std::vector<Elem> elems;
  std::string format, line;
  while (std::getline(hdr, line)) {
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if (w == "format") ls >> format;
    else if (w == "element") {
      Elem e;
      ls >> e.name >> e.count;
      elems.push_back(e);
    } else if (w == "property" && !elems.empty()) {
      Prop p;
      ls >> p.type;
      if (p.type == "list") p.list = true, ls >> p.count_type >> p.type;
      ls >> p.name;
      elems.back().props.push_back(p);
    }
  }
  if (format != "ascii" && format != "binary_little_endian")
    throw InputError(path + ": PLY format '" + format + "' not supported (ascii or binary_little_endian)");
  auto size_of = [&](const std::string& t) -> int {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    throw InputError(path + ": PLY property type '" + t + "' not supported");
  };
  std::size_t pos = body;
  auto read_bin = [&](const std::string& t) -> double {
    const int n = size_of(t);
    if (pos + n > data.size()) throw InputError(path + ": PLY data truncated");
    const char* c = data.data() + pos;
    pos += n;
    if (t == "char" || t == "int8") return double(*reinterpret_cast<const std::int8_t*>(c));
    if (t == "uchar" || t == "uint8") return double(*reinterpret_cast<const std::uint8_t*>(c));
    if (t == "short" || t == "int16") { std::int16_t v; std::memcpy(&v, c, 2); return v; }
    if (t == "ushort" || t == "uint16") { std::uint16_t v; std::memcpy(&v, c, 2); return v; }
    if (t == "int" || t == "int32") { std::int32_t v; std::memcpy(&v, c, 4); return v; }
    if (t == "uint" || t == "uint32") { std::uint32_t v; std::memcpy(&v, c, 4); return v; }
    if (t == "float" || t == "float32") { float v; std::memcpy(&v, c, 4); return v; }
    double v;
    std::memcpy(&v, c, 8);
    return v;
  };
  std::istringstream txt(format == "ascii" ? data.substr(body) : std::string());
  auto read_one = [&](const std::string& t) -> double {
    if (format != "ascii") return read_bin(t);
    double v;
    if (!(txt >> v)) throw InputError(path + ": PLY data truncated or malformed");
    return v;
  };
  TriSurface s;
  for (const auto& e : elems) {
    if (e.name != "vertex" && e.name != "face") break;  // trailing elements are not needed
    if (e.count < 0 || e.count > 100000000) throw InputError(path + ": PLY element count out of range");
    for (long r = 0; r < e.count; ++r) {
      std::array<double, 3> p{0, 0, 0};
      for (const auto& pr : e.props) {
        if (pr.list) {
          const long n = long(read_one(pr.count_type));
          if (n < 0 || n > 1000) throw InputError(path + ": PLY list length out of range");
          std::vector<long> idx(n);
          for (long k = 0; k < n; ++k) idx[k] = long(read_one(pr.type));
          if (e.name == "face" && (pr.name == "vertex_indices" || pr.name == "vertex_index"))
            for (long k = 1; k + 1 < n; ++k) s.tris.push_back({idx[0], idx[k], idx[k + 1]});
        } else {
          const double v = read_one(pr.type);
          if (e.name == "vertex") {
            if (pr.name == "x") p[0] = v;
            if (pr.name == "y") p[1] = v;
            if (pr.name == "z") p[2] = v;
          }
        }
      }
      if (e.name == "vertex") s.pts.push_back(p);
    }
  }
  if (s.pts.empty()) throw InputError(path + ": PLY file without vertices");
  return s;
}

Heightfield scaled_triangles(TriSurface s, double scale, const std::string& path) {
  for (auto& p : s.pts)
    for (double& c : p) c *= scale;
  if (s.tris.empty()) return heightfield_from_points(s.pts, path);
  return heightfield_from_triangles(s.pts, s.tris, path);
}

Heightfield from_h5_field(const h5::File& f, const Mesh& m, const std::string& name) {
  const Field fl = read_field(f, name, m);
  if (fl.location != Location::Point || fl.components() != 1)
    throw InputError(f.where("/fields/" + name) + "expected a scalar point field");
  std::vector<std::array<double, 3>> pts(m.num_points());
  for (Index k = 0; k < m.num_points(); ++k) pts[k] = {m.points(k, 0), m.points(k, 1), fl.values(k, 0)};
  return heightfield_from_points(pts, f.path() + ": " + name);
}

}  // namespace

Heightfield read_surface(const std::string& path, double scale) {
  const std::string ext = lower_ext(path);
  if (ext == ".stl") return scaled_triangles(read_stl(path), scale, path);
  if (ext == ".ply") return scaled_triangles(read_ply(path), scale, path);
  const auto rows = read_table(path);
  if (rows.front().size() != 3)
    throw InputError(path + ": expected 3 numbers a line (x, y, z), got " + std::to_string(rows.front().size()));
  std::vector<std::array<double, 3>> pts;
  pts.reserve(rows.size());
  for (const auto& r : rows) pts.push_back({r[0] * scale, r[1] * scale, r[2] * scale});
  return heightfield_from_points(pts, path);
}

FracturePair read_fracture(const std::string& spec, double scale) {
  FracturePair fp;
  fp.source = spec;
  const auto comma = spec.find(',');
  if (comma != std::string::npos) {
    fp.upper = read_surface(spec.substr(0, comma), scale);
    fp.lower = read_surface(spec.substr(comma + 1), scale);
    return fp;
  }
  if (h5::is_hdf5(spec) || lower_ext(spec) == ".h5" || lower_ext(spec) == ".hdf5") {
    const h5::File f = h5::File::open_read(spec);
    const Mesh m = read_mesh_h5(f);
    fp.upper = from_h5_field(f, m, "upper");
    fp.lower = from_h5_field(f, m, "lower");
    return fp;
  }
  const auto rows = read_table(spec);
  if (rows.front().size() != 4)
    throw InputError(spec + ": expected 4 numbers a line (x, y, z_upper, z_lower), got " +
                     std::to_string(rows.front().size()) + "; give a single surface per wall as UPPER,LOWER");
  std::vector<std::array<double, 3>> up, lo;
  for (const auto& r : rows) up.push_back({r[0] * scale, r[1] * scale, r[2] * scale}), lo.push_back({r[0] * scale, r[1] * scale, r[3] * scale});
  fp.upper = heightfield_from_points(up, spec + ": upper");
  fp.lower = heightfield_from_points(lo, spec + ": lower");
  return fp;
}

}  // namespace fracfsi::rough

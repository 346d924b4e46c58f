#include "app/solid_options.hpp"

#include "base/error.hpp"
#include "la/linear_solver.hpp"
#include "la/petsc_solver.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi::solid {

void declare_solid_options(Options& o, const std::string& prefix) {
  o.option("young", "E | REGION=E", "Young's modulus in Pa, for all cells or one region", "1e10", true);
  o.option("poisson", "NU | REGION=NU", "Poisson's ratio, for all cells or one region", "0.33", true);
  o.option("displace", "NAME=UX,UY[,UZ]", "prescribed displacement (m) on a boundary; a component may be 'free' "
           "(roller: free,0) (later ones win on shared nodes)", "", true);
  o.option("traction", "NAME=TX,TY[,TZ]", "traction vector (Pa) on a boundary", "", true);
  o.option("contact", "MORTAR:NONMORTAR", "contact pair of boundaries; the non-mortar side carries the "
           "multiplier and is projected onto the mortar side", "", true);
  o.option(prefix + "search-distance", "D", "how far (m) the projection looks along the normals; -1: half the body size", "-1");
  o.option(prefix + "max-iterations", "N", "semismooth Newton steps before giving up", "50");
  o.option(prefix + "linear-solver", "KIND", std::string("solver of the SPD steps: cholmod, auto, umfpack, cg") +
           (have_petsc_solver() ? ", petsc (KSP, MPI-distributed; PETSc options after the tool's own)" : ""),
           "cholmod");
  if (!prefix.empty()) o.alias("search-distance", prefix + "search-distance");
}

SolidSetup solid_setup_from_options(const Options& o, const Mesh& mesh, const std::string& source,
                                    const std::string& prefix) {
  // Materials: a global value (--young E) and overrides per region (--young REGION=E).
  Material fallback;
  std::vector<std::pair<std::string, double>> young, poisson;
  for (const char* key : {"young", "poisson"})
    for (const std::string& v : o.get_all(key)) {
      if (v.find('=') == std::string::npos) {
        (std::string(key) == "young" ? fallback.young : fallback.poisson) = to_double(key, v);
        continue;
      }
      const auto [region, text] = name_value(key, v);
      (std::string(key) == "young" ? young : poisson).emplace_back(region, to_double(key, text));
    }
  SolidSetup s{MaterialMap(mesh, fallback), {}, {}, -1, {}};
  for (const auto& [region, E] : young) s.materials.set_young(mesh, region, E, source);
  for (const auto& [region, nu] : poisson) s.materials.set_poisson(mesh, region, nu, source);
  s.materials.validate();
  for (const auto& v : o.get_all("displace")) s.loads.displace.push_back(parse_displacement("displace", v, mesh.dim));
  for (const auto& v : o.get_all("traction")) {
    s.loads.traction.push_back(parse_traction("traction", v, mesh.dim));
    boundary_facets(mesh, s.loads.traction.back().boundary, source + ": option '--traction'");  // names the mesh file
  }
  for (const auto& v : o.get_all("contact")) s.pairs.push_back(parse_contact_pair(v));
  check_load_boundaries(mesh, s.loads, source);
  s.search_distance = o.get_double(prefix + "search-distance");
  s.newton.max_iterations = int(o.get_int(prefix + "max-iterations"));
  s.newton.linear_solver = o.get_choice(prefix + "linear-solver", solver_kinds());
  if (s.newton.max_iterations < 1) throw UsageError("option '--" + prefix + "max-iterations': must be >= 1");
  return s;
}

}  // namespace fracfsi::solid

// solve-contact: multibody linear elasticity with frictionless dual-mortar contact by semismooth
// Newton (paper Secs. "Governing equations", "Weak Formulation", "Algorithm and Discretization").
//   solve-contact blocks.msh --displace bottom=0,0 --displace top=free,-1e-4 --contact lower_top:upper_bottom -o out.h5
#include <cstdio>

#include "cli/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/output_file.hpp"
#include "solid/contact_problem.hpp"
#include "solid/mortar_pairs.hpp"

using namespace fracfsi;
using namespace fracfsi::solid;

namespace {

std::string vec_text(const Eigen::Vector3d& v, int dim) {
  char buf[96];
  if (dim == 2) std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", v[0], v[1]);
  else std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v[0], v[1], v[2]);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  Options opts("solve-contact", "SOLID_MESH -o OUT.h5 [options]",
               "Quasi-static linear elasticity (Hooke; P1 triangles in plane strain, P1 tetrahedra) of one or more\n"
               "bodies (the mesh's connected parts) with frictionless contact between named boundary pairs:\n"
               "dual mortar operator T_C, linearised non-penetration (u2 - T_C u1) . n <= g, semismooth Newton\n"
               "(primal-dual active set) with SPD steps by CHOLMOD. Writes displacement, contact_pressure,\n"
               "active, gap, von_mises and /results/{contact_force,contact_area,reaction,newton_iterations}.");
  opts.positionals("SOLID_MESH", "the solid mesh (.h5 or gmsh .msh), bodies = regions", 1, 1);
  opts.option("young", "E | REGION=E", "Young's modulus in Pa, for all cells or one region", "1e10", true);
  opts.option("poisson", "NU | REGION=NU", "Poisson's ratio, for all cells or one region", "0.33", true);
  opts.option("displace", "NAME=UX,UY[,UZ]", "prescribed displacement (m) on a boundary; a component may be 'free' "
              "(roller: free,0) (later ones win on shared nodes)", "", true);
  opts.option("traction", "NAME=TX,TY[,TZ]", "traction vector (Pa) on a boundary", "", true);
  opts.option("body-force", "FX,FY[,FZ]", "body force density (N/m^3) on all cells");
  opts.option("contact", "MORTAR:NONMORTAR", "contact pair of boundaries; the non-mortar side carries the "
              "multiplier and is projected onto the mortar side", "", true);
  opts.option("fluid-force", "FILE.h5", "nodal forces /fields/force (N; N/m in 2D), one row per point of SOLID_MESH");
  opts.option("search-distance", "D", "how far (m) the projection looks along the normals; -1: half the body size", "-1");
  opts.option("max-iterations", "N", "semismooth Newton steps before giving up", "50");
  opts.option("linear-solver", "KIND", "solver of the SPD steps: cholmod, auto, umfpack, cg", "cholmod");
  opts.output(true);
  opts.epilog("Exit 1 when the active set cycles, when a body is not held against rigid motion (named), or when a\n"
              "pair's projection finds nothing (named). Layout of the output: docs/contact.md.");
  return run_tool(argc, argv, opts, [&](Run& run) {
    // 1. Read the mesh: the bodies are its connected parts.
    const std::string mesh_path = run.input(opts.inputs().at(0));
    const Mesh mesh = read_mesh(mesh_path);
    const int dim = mesh.dim;
    // 2. Materials: a global value (--young E) and overrides per region (--young REGION=E).
    Material fallback;
    auto per_region = [&](const char* key) {
      std::vector<std::pair<std::string, double>> r;
      for (const std::string& v : opts.get_all(key)) {
        if (v.find('=') == std::string::npos) {
          (std::string(key) == "young" ? fallback.young : fallback.poisson) = Options::to_double(key, v);
          continue;
        }
        const auto [region, text] = Options::name_value(key, v);
        r.emplace_back(region, Options::to_double(key, text));
      }
      return r;
    };
    const auto young = per_region("young"), poisson = per_region("poisson");
    MaterialMap materials(mesh, fallback);
    for (const auto& [region, E] : young) materials.set_young(mesh, region, E, mesh_path);
    for (const auto& [region, nu] : poisson) materials.set_poisson(mesh, region, nu, mesh_path);
    materials.validate();
    // 3. Boundary conditions and loads.
    LoadCase loads;
    for (const auto& v : opts.get_all("displace")) loads.displace.push_back(parse_displacement("displace", v, dim));
    for (const auto& v : opts.get_all("traction")) loads.traction.push_back(parse_traction("traction", v, dim));
    if (opts.has("body-force")) {
      const auto b = opts.get_numbers("body-force", dim);
      for (int c = 0; c < dim; ++c) loads.body_force[c] = b[c];
    }
    if (opts.has("fluid-force")) loads.nodal_force = read_nodal_force(run.input(opts.get("fluid-force")), mesh);
    // 4. Contact pairs and their mortar operators T_C (dual multipliers, D diagonal).
    std::vector<ContactPair> pairs;
    for (const auto& v : opts.get_all("contact")) pairs.push_back(parse_contact_pair(v));
    const auto mortar = assemble_contact_operators(mesh, pairs, mesh_path, opts.get_double("search-distance"));
    // 5. Set up, assemble, solve.
    ContactProblem problem(mesh);
    problem.setup(materials, loads, pairs, mortar);
    run.log(std::to_string(problem.bodies().size()) + " bodies, " + std::to_string(mesh.num_points() * dim) +
            " dofs, " + std::to_string(problem.contact().nodes.size()) + " contact nodes");
    if (!problem.contact().dropped.empty())
      run.decide("contact at prescribed nodes", std::to_string(problem.contact().dropped.size()) +
                 " non-mortar nodes whose normal displacement is prescribed carry no contact constraint");
    if (!problem.contact().partial.empty())
      run.decide("contact at the rim", std::to_string(problem.contact().partial.size()) +
                 " non-mortar nodes whose support projects only partly onto the mortar side (|sum_i T_ki - 1| > 1e-3) "
                 "carry no contact constraint");
    problem.assemble();
    NewtonOptions newton;
    newton.max_iterations = int(opts.get_int("max-iterations"));
    newton.linear_solver = opts.get("linear-solver");
    problem.solve(newton, [&](int it, const NewtonStep& s) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "newton %d: %ld active, %ld unknowns, +%ld -%ld, %.3g s", it, long(s.active),
                    long(s.unknowns), long(s.entered), long(s.left), s.seconds);
      run.log(buf);
    });
    // 6. Write fields and results.
    OutputFile out(opts.output_path());
    write_mesh(out.h5(), mesh);
    problem.output(out.h5());
    out.commit(run.prov);
    // 7. One line: iterations, contact force, reaction.
    std::string s = std::to_string(problem.solution().iterations) + " Newton iterations";
    for (const PairResult& p : problem.pair_results())
      s += ", contact " + p.name + " force " + vec_text(p.force, dim) + " area " + std::to_string(p.area);
    for (const Reaction& r : problem.reactions()) s += ", reaction " + r.boundary + " " + vec_text(r.force, dim);
    run.summary = s;
  });
}

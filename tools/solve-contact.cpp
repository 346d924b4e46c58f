// solve-contact: multibody linear elasticity with frictionless dual-mortar contact by semismooth
// Newton (paper Secs. "Governing equations", "Weak Formulation", "Algorithm and Discretization").
//   solve-contact blocks.msh --displace bottom=0,0 --displace top=free,-1e-4 --contact lower_top:upper_bottom -o out.h5
#include <cstdio>

#include "app/side_names.hpp"
#include "app/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/output_file.hpp"
#include "solid/contact_problem.hpp"
#include "solid/mortar_pairs.hpp"
#include "app/solid_options.hpp"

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
  declare_solid_options(opts);
  opts.option("body-force", "FX,FY[,FZ]", "body force density (N/m^3) on all cells");
  opts.option("fluid-force", "FILE.h5", "nodal forces /fields/force (N; N/m in 2D), one row per point of SOLID_MESH");
  opts.output(true);
  opts.epilog("Exit 1 when the active set cycles, when a body is not held against rigid motion (named), or when a\n"
              "pair's projection finds nothing (named). Layout of the output: docs/contact.md.");
  return run_tool(argc, argv, opts, [&](Run& run) {
    run.output();  // checked before any work
    // 1. Read the mesh: the bodies are its connected parts.
    const std::string mesh_path = run.input(opts.inputs().at(0));
    Mesh mesh = read_mesh(mesh_path);
    add_axis_sides(mesh, opts);
    const int dim = mesh.dim;
    // 2. Materials, boundary conditions, loads and contact pairs.
    SolidSetup setup = solid_setup_from_options(opts, mesh, mesh_path);
    const MaterialMap& materials = setup.materials;
    LoadCase& loads = setup.loads;
    const std::vector<ContactPair>& pairs = setup.pairs;
    if (opts.has("body-force")) {
      const auto b = opts.get_numbers("body-force", dim);
      for (int c = 0; c < dim; ++c) loads.body_force[c] = b[c];
    }
    if (opts.has("fluid-force")) loads.nodal_force = read_nodal_force(run.input(opts.get("fluid-force")), mesh);
    // 3. The mortar operators T_C of the pairs (dual multipliers, D diagonal).
    const auto mortar = assemble_contact_operators(mesh, pairs, mesh_path, setup.search_distance);
    // 4. Set up, assemble, solve.
    ContactProblem problem(mesh);
    problem.setup(materials, loads, pairs, mortar);
    run.log(std::to_string(problem.bodies().size()) + " bodies, " + std::to_string(mesh.num_points() * dim) +
            " dofs, " + std::to_string(problem.contact().nodes.size()) + " contact nodes");
    for (const auto& [what, choice] : contact_decisions(problem.contact())) run.decide(what, choice);
    problem.assemble();
    problem.solve(setup.newton, [&](int it, const NewtonStep& s) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "newton %d: %ld active, %ld unknowns, +%ld -%ld, %.3g s", it, long(s.active),
                    long(s.unknowns), long(s.entered), long(s.left), s.seconds);
      run.log(buf);
    });
    // 5. Write fields and results.
    OutputFile& out = run.open(opts.output_path());
    write_mesh(out.h5(), mesh);
    problem.output(out.h5());
    run.commit();
    // 6. One line: iterations, contact force, reaction.
    std::string s = std::to_string(problem.solution().iterations) + " Newton iterations";
    for (const PairResult& p : problem.pair_results())
      s += ", contact " + p.name + " force " + vec_text(p.force, dim) + " area " + std::to_string(p.area);
    for (const Reaction& r : problem.reactions()) s += ", reaction " + r.boundary + " " + vec_text(r.force, dim);
    run.summary = s;
  });
}

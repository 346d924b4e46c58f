#include "app/model_decisions.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "base/error.hpp"
#include "base/format.hpp"
#include "mesh/quality.hpp"
#include "reynolds/reynolds_validity.hpp"
#include "solid/bodies.hpp"

namespace fracfsi {

namespace {

std::string num(double v) { return format_number(v); }

std::vector<Index> named_boundary_nodes(const Mesh& m, const std::string& name) {
  std::set<Index> nodes;
  const auto it = m.boundaries.find(name);
  if (it == m.boundaries.end()) return {};
  for (Index f : it->second) {
    const auto [b, r] = m.locate_facet(f);
    const CellBlock& blk = m.facets[std::size_t(b)];
    for (Index a = 0; a < blk.conn.cols(); ++a) nodes.insert(blk.conn(r, a));
  }
  return {nodes.begin(), nodes.end()};
}

Eigen::Vector3d centroid(const Mesh& m, const std::vector<Index>& nodes) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (Index n : nodes) c += m.points.row(n).transpose();
  return nodes.empty() ? c : Eigen::Vector3d(c / double(nodes.size()));
}

double total_measure(const Mesh& m) {
  double s = 0;
  for (const CellBlock& b : m.cells)
    for (Index r = 0; r < b.size(); ++r) s += cell_measure(m, b, r);
  return s;
}

void check_mode(const Options& o, const std::string& option, const std::vector<std::string>& allowed) {
  const std::string v = o.get(option);
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return;
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i) list += (i ? (i + 1 == allowed.size() ? " or " : ", ") : "") + allowed[i];
  throw UsageError("option '--" + option + "': expected " + list + ", got '" + v + "'");
}

}  // namespace

// --- flow -------------------------------------------------------------------------------------
std::string ReynoldsEstimate::text() const {
  std::string s = "Re = rho U w / mu = " + num(reynolds) + " (U = " + num(velocity) + " m/s " + velocity_source +
                  "; w = " + num(width) + " m, " + width_source + ")";
  return s;
}

ReynoldsEstimate estimate_reynolds(const Mesh& fluid, const FluidParameters& prm, const FluidBoundaryConditions& bc,
                                   double channel_width, const Mesh* solid, double solid_speed) {
  ReynoldsEstimate e;
  const int d = fluid.dim;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (Index p = 0; p < fluid.num_points(); ++p) {
    lo = lo.cwiseMin(fluid.points.row(p).transpose());
    hi = hi.cwiseMax(fluid.points.row(p).transpose());
  }
  const Eigen::Vector3d ext = (hi - lo).cwiseMax(0.0);
  // The flow direction and length: from the highest to the lowest prescribed pressure.
  int axis = 0;
  for (int k = 1; k < d; ++k)
    if (ext[k] > ext[axis]) axis = k;
  e.length = ext[axis];
  if (!bc.pressure.empty()) {
    auto hi_p = bc.pressure.begin(), lo_p = bc.pressure.begin();
    for (auto it = bc.pressure.begin(); it != bc.pressure.end(); ++it) {
      e.max_pressure = std::max(e.max_pressure, std::abs(it->second));
      if (it->second > hi_p->second) hi_p = it;
      if (it->second < lo_p->second) lo_p = it;
    }
    if (bc.pressure.size() >= 2) {
      e.pressure_drop = hi_p->second - lo_p->second;
      const Eigen::Vector3d dir = centroid(fluid, named_boundary_nodes(fluid, lo_p->first)) -
                                  centroid(fluid, named_boundary_nodes(fluid, hi_p->first));
      if (dir.norm() > 1e-12 * ext.norm()) {
        e.length = dir.norm();
        axis = 0;
        for (int k = 1; k < d; ++k)
          if (std::abs(dir[k]) > std::abs(dir[axis])) axis = k;
      }
    } else {
      e.pressure_drop = std::abs(hi_p->second);  // against the do-nothing outflows (p ~ 0)
    }
  }
  // The width across the flow.
  double cross_min = 1e300, cross_max = 0;
  for (int k = 0; k < d; ++k)
    if (k != axis) cross_min = std::min(cross_min, ext[k]), cross_max = std::max(cross_max, ext[k]);
  if (channel_width > 0) {
    e.width = channel_width;
    e.width_source = "--channel-width (the scene's aperture)";
  } else {
    // The mean open width: what the fluid leaves open, spread over the box's length (and depth) along
    // the flow; a box gives its height, a body-fitted channel mesh and the same channels immersed in a
    // box (fictitious domain) give the same width.
    const bool immersed = solid && solid->num_cells() > 0;
    const double open = std::max(total_measure(fluid) - (immersed ? total_measure(*solid) : 0.0), 0.0);
    const double w = ext[axis] > 0 ? open / (ext[axis] * (d == 3 ? cross_max : 1.0)) : cross_min;
    e.width = std::min(w, cross_min);
    e.width_source = std::string("the mean open width ") + (immersed ? "(|fluid| - |solid|)" : "|fluid|") + " / (L" +
                     (d == 3 ? " * depth" : "") + ") of the mesh" + (immersed ? "es" : "");
  }
  const double w = e.width, mu = prm.viscosity;
  auto take = [&](double u, const std::string& src) {
    if (u > e.velocity) e.velocity = u, e.velocity_source = src;
  };
  e.velocity_source = "(no flow is driven)";
  if (e.pressure_drop > 0 && e.length > 0)
    take(w * w * e.pressure_drop / (12 * mu * e.length),
         "by the cubic law w^2 dp / (12 mu L), dp = " + num(e.pressure_drop) + " Pa over L = " + num(e.length) + " m");
  for (const auto& [n, v] : bc.velocity) take(v.norm(), "prescribed on '" + n + "'");
  for (const auto& [n, v] : bc.parabolic_inflow) take(std::abs(v), "peak inflow on '" + n + "'");
  if (prm.body_force) {
    const Eigen::Vector3d f = prm.body_force(0.5 * (lo + hi), 0.0);
    take(w * w * f.norm() / (12 * mu), "by the cubic law w^2 |f| / (12 mu) of the body force");
  }
  if (solid_speed > 0) take(solid_speed, "of the moving solid");
  e.reynolds = prm.density * e.velocity * w / mu;
  e.stress = std::max({e.max_pressure, e.pressure_drop, prm.density * e.velocity * e.velocity,
                       w > 0 ? mu * e.velocity / w : 0.0});
  return e;
}

void declare_flow_model_options(Options& o, bool with_reynolds) {
  o.option("flow", "MODEL", std::string("auto (Stokes when the Reynolds estimate is below --stokes-below), stokes, "
           "navier-stokes") + (with_reynolds ? ", reynolds (the Reynolds equation on the --contact pairs' fractures, "
           "no fluid mesh; never chosen by auto)" : ""), "auto");
  o.option("stokes-below", "RE", "--flow auto: Stokes below this Reynolds estimate rho U w / mu", "1");
  o.option("laminar-below", "RE",
           "--flow auto, steady: refuse (exit 2) at or above this Reynolds estimate, where plane-channel flow is no "
           "longer steady and laminar (transition from about 1000, Patel & Head 1969); --flow navier-stokes or "
           "--time-step forces the solve",
           "1000");
  o.option("channel-width", "W", "width (m) for the Reynolds estimate, e.g. the mean aperture; default: from the mesh");
}

double channel_width_option(const Options& o) {
  if (!o.has("channel-width")) return 0;
  const double w = o.get_double("channel-width");
  if (!(w > 0)) throw UsageError("option '--channel-width': must be positive (m)");
  return w;
}

bool reynolds_flow(const Options& o) {
  if (o.get("flow") != "reynolds") return false;
  if (o.has("stokes")) throw UsageError("option '--stokes' contradicts '--flow reynolds'");
  return true;
}

Decision reynolds_flow_decision() {
  return {"flow", "reynolds (forced by --flow reynolds): the Reynolds equation (local cubic law) on the contact "
                  "pairs' fractures, its pressure on both faces of each; --flow auto never chooses it in fsi-step"};
}

Decision decide_flow_model(const Options& o, FluidSetup& setup, const ReynoldsEstimate& re) {
  check_mode(o, "flow", {"auto", "stokes", "navier-stokes"});
  std::string mode = o.get("flow");
  std::string by = "--flow " + mode;
  if (o.has("stokes")) {
    if (o.has("flow") && mode != "stokes")
      throw UsageError("option '--stokes' contradicts '--flow " + mode + "'");
    mode = "stokes", by = "--stokes";
  }
  const double below = o.get_double("stokes-below");
  if (!(below >= 0)) throw UsageError("option '--stokes-below': must be >= 0");
  const std::string est = re.text() + ", threshold " + num(below) + " (--stokes-below)";
  if (mode == "stokes") {
    setup.prm.stokes = true;
    return {"flow", "Stokes (forced by " + by + "; " + est + ")"};
  }
  if (mode == "navier-stokes") {
    setup.prm.stokes = false;
    return {"flow", "Navier-Stokes (forced by " + by + "; " + est + ")"};
  }
  // A steady laminar solve far above the transition (the paper's 1 MPa through a 1 mm fracture: Re ~ 1e4)
  // would take hours to describe a flow that is neither steady nor laminar: refused under auto.
  const double laminar = o.get_double("laminar-below");
  if (!(laminar > 0)) throw UsageError("option '--laminar-below': must be positive");
  const bool steady = !o.has("time-step") || !(o.get_double("time-step") > 0);
  if (steady && re.reynolds >= laminar && re.reynolds >= below)  // (a raised --stokes-below keeps Stokes)
    throw UsageError("flow: " + re.text() + " is at or above --laminar-below " + num(laminar) +
                     ": a steady laminar solve does not describe this flow (plane-channel transition from Re ~ 1000, "
                     "Patel & Head 1969); lower the pressure drop (Re scales with dp w^3), or force it with --flow "
                     "navier-stokes or a transient run (--time-step)");
  setup.prm.stokes = re.reynolds < below;
  return {"flow", std::string(setup.prm.stokes ? "Stokes (auto: " : "Navier-Stokes (auto: ") + est +
                      (setup.prm.stokes ? ": convection negligible" : ": convection kept") +
                      "; override with --flow stokes|navier-stokes)"};
}

// --- solid ------------------------------------------------------------------------------------
RigidEstimate estimate_rigid(const Mesh& solid, const solid::SolidSetup& s, const Mesh& fluid,
                             const ReynoldsEstimate& re, bool with_fluid) {
  RigidEstimate e;
  const int d = solid.dim;
  const solid::LoadCase& L = s.loads;
  if (L.displace.empty()) e.why_not = "no --displace condition holds the solid";
  for (const auto& spec : L.displace) {
    if (!e.why_not.empty()) break;
    for (int k = 0; k < d; ++k) {
      if (!spec.fixed[std::size_t(k)]) {
        e.why_not = "--displace " + spec.boundary + " leaves a component free";
        break;
      }
      if (spec.value[std::size_t(k)] != 0) {
        e.why_not = "--displace " + spec.boundary + " is nonzero";
        break;
      }
    }
  }
  if (e.why_not.empty() && !L.traction.empty()) e.why_not = "--traction on " + L.traction.front().boundary;
  if (e.why_not.empty() && L.body_force.norm() > 0) e.why_not = "a body force acts";
  // Every body held at >= dim non-collinear nodes (otherwise it could move rigidly).
  const solid::Bodies bodies = solid::find_bodies(solid);
  if (e.why_not.empty()) {
    std::vector<std::vector<Index>> held(std::size_t(bodies.size()));
    std::set<Index> nodes;
    for (const auto& spec : L.displace)
      for (Index n : named_boundary_nodes(solid, spec.boundary)) nodes.insert(n);
    for (Index n : nodes)
      if (bodies.node_body[std::size_t(n)] >= 0) held[std::size_t(bodies.node_body[std::size_t(n)])].push_back(n);
    for (int b = 0; b < bodies.size() && e.why_not.empty(); ++b) {
      const auto& h = held[std::size_t(b)];
      const double tol = 1e-9 * bodies.list[std::size_t(b)].size;
      bool ok = false;
      if (!h.empty()) {
        const Eigen::Vector3d p0 = solid.points.row(h[0]).transpose();
        Index far = h[0];
        double dmax = 0;
        for (Index n : h)
          if ((solid.points.row(n).transpose() - p0).norm() > dmax) dmax = (solid.points.row(n).transpose() - p0).norm(), far = n;
        if (d == 2) ok = dmax > tol;
        else if (dmax > tol) {
          const Eigen::Vector3d a = solid.points.row(far).transpose() - p0;
          for (Index n : h) {
            const Eigen::Vector3d q = solid.points.row(n).transpose() - p0;
            if (a.cross(q).norm() > tol * dmax) {
              ok = true;
              break;
            }
          }
        }
      }
      if (!ok) e.why_not = bodies.list[std::size_t(b)].name + " is not held at " + std::to_string(d) + " non-collinear nodes";
    }
  }
  e.held_at_zero = e.why_not.empty();
  // The fluid's load: stress scale, and an upper estimate of the displacement it causes per body,
  // sigma L (L / t)^3 / E (a slender cantilever's bending; L the body's size, t its thinnest extent).
  if (with_fluid) e.stress = re.stress;
  double E_min = 1e300;
  for (Index c = 0; c < s.materials.size(); ++c) E_min = std::min(E_min, s.materials[c].young);
  std::vector<Eigen::Vector3d> lo(std::size_t(bodies.size()), Eigen::Vector3d::Constant(1e300)),
      hi(std::size_t(bodies.size()), Eigen::Vector3d::Constant(-1e300));
  for (Index p = 0; p < solid.num_points(); ++p) {
    const int b = bodies.node_body[std::size_t(p)];
    if (b < 0) continue;
    lo[std::size_t(b)] = lo[std::size_t(b)].cwiseMin(solid.points.row(p).transpose());
    hi[std::size_t(b)] = hi[std::size_t(b)].cwiseMax(solid.points.row(p).transpose());
  }
  for (int b = 0; b < bodies.size(); ++b) {
    double size2 = 0, thinnest = 1e300;  // plain loops: gcc 12 sees Eigen's head(d) on a Vector3d out of bounds
    for (int c = 0; c < d; ++c) {
      const double ext = hi[std::size_t(b)][c] - lo[std::size_t(b)][c];
      size2 += ext * ext;
      thinnest = std::min(thinnest, ext);
    }
    const double size = std::sqrt(size2), t = std::max(thinnest, 1e-12 * size);
    const double slender = size / t;
    e.displacement = std::max(e.displacement, e.stress * size * slender * slender * slender / E_min);
  }
  double h = 1e300;
  for (const CellBlock& b : fluid.cells)
    for (Index r = 0; r < b.size(); ++r) h = std::min(h, cell_diameter(fluid, b, r));
  e.resolution = std::min(h, re.width > 0 ? re.width : h);
  e.ratio = e.resolution > 0 ? e.displacement / e.resolution : 0;
  return e;
}

void declare_solid_model_options(Options& o) {
  o.option("model-solid", "MODEL", "auto (rigid when held at zero displacement and the fluid's load is negligible), "
           "elastic, rigid", "auto");
  o.option("rigid-below", "R", "--model-solid auto: rigid when the estimated fluid-driven displacement is below R "
           "times the fluid's resolution", "1e-6");
  o.option("model-contact", "MODEL", "auto (dual-mortar contact on the --contact pairs, none without), none", "auto");
}

bool decide_solid_model(const Options& o, const RigidEstimate& est, Decision& out) {
  check_mode(o, "model-solid", {"auto", "elastic", "rigid"});
  std::string mode = o.get("model-solid"), by = "--model-solid " + mode;
  if (o.has("rigid")) {
    if (o.has("model-solid") && mode != "rigid")
      throw UsageError("option '--rigid' contradicts '--model-solid " + mode + "'");
    mode = "rigid", by = "--rigid";
  }
  const double below = o.get_double("rigid-below");
  if (!(below >= 0)) throw UsageError("option '--rigid-below': must be >= 0");
  const std::string held = est.held_at_zero ? "held at zero displacement" : "not held at zero (" + est.why_not + ")";
  const std::string load = "fluid-driven displacement <= " + num(est.displacement) + " m (stress " + num(est.stress) +
                           " Pa) = " + num(est.ratio) + " of the fluid's resolution " + num(est.resolution) +
                           " m, threshold " + num(below) + " (--rigid-below)";
  if (mode == "rigid") {
    out = {"solid", "rigid (forced by " + by + "): no solid solve, the displacement is kept"};
    return true;
  }
  if (mode == "elastic") {
    out = {"solid", "elastic (forced by " + by + "; " + held + ", " + load + ")"};
    return false;
  }
  const bool rigid = est.held_at_zero && est.ratio < below;
  if (rigid)
    out = {"solid", "rigid (auto: " + held + ", " + load + "): no solid solve, no contact; override with "
                    "--model-solid elastic"};
  else
    out = {"solid", "elastic (auto: " + held + (est.held_at_zero ? ", " + load : "") +
                    "); override with --model-solid rigid"};
  return rigid;
}

Decision decide_contact_model(const Options& o, solid::SolidSetup& s, bool rigid) {
  check_mode(o, "model-contact", {"auto", "none"});
  const std::size_t n = s.pairs.size();
  const std::string pairs = std::to_string(n) + " --contact pair" + (n == 1 ? "" : "s");
  if (rigid) {
    s.pairs.clear();
    return {"contact", std::string("none (rigid solid: the bodies do not move") +
                           (n ? "; " + pairs + " not solved)" : "; no --contact pairs)")};
  }
  if (o.get("model-contact") == "none") {
    s.pairs.clear();
    return {"contact", "none (forced by --model-contact none; " + pairs +
                           " not solved: the elasticity solve alone, bodies may interpenetrate)"};
  }
  if (n == 0) return {"contact", "none (auto: no --contact pairs): the elasticity solve alone"};
  return {"contact", "frictionless dual-mortar contact on " + pairs +
                         " (auto), semismooth Newton; override with --model-contact none"};
}

// --- reynolds -----------------------------------------------------------------------------------
void declare_reynolds_model_options(Options& o) {
  o.option("flow", "MODEL", "auto (refuse where the local cubic law does not hold: Re a/lambda or the rms aperture "
           "slope not below --reduced-reynolds-below, --aperture-slope-below), reynolds (force it)", "auto");
  o.option("reduced-reynolds-below", "R", "--flow auto: the cubic law needs Re a/lambda below R (measured: " +
           default_text(kReynoldsTargetError * 100) + " % flow error, docs/reynolds.md)",
           default_text(kReducedReynoldsBelow));
  o.option("aperture-slope-below", "S", "--flow auto: the cubic law needs the rms aperture slope below S (measured: " +
           default_text(kReynoldsTargetError * 100) + " % flow error, docs/reynolds.md)",
           default_text(kApertureSlopeBelow));
}

Decision decide_reynolds_model(const Options& o, const ReynoldsValidity& v, const std::string& source) {
  check_mode(o, "flow", {"auto", "reynolds"});
  // The tools that declare the thresholds' options (solve-reynolds) take them; others (fsi-step) the defaults.
  auto threshold = [&](const char* name, double measured_value) {
    return o.get(name).empty() ? measured_value : o.get_positive(name);
  };
  const double re_below = threshold("reduced-reynolds-below", kReducedReynoldsBelow);
  const double slope_below = threshold("aperture-slope-below", kApertureSlopeBelow);
  const bool measured = re_below == kReducedReynoldsBelow && slope_below == kApertureSlopeBelow;
  const std::string est = "Re a/lambda = " + num(v.reduced_reynolds) + " (max rho |q| / mu = " + num(v.reynolds) +
                          ", lambda = " + num(v.correlation_length) + " m, " + v.length_source +
                          "), rms aperture slope " + num(v.slope) + "; thresholds " + num(re_below) + ", " +
                          num(slope_below) +
                          (measured ? " (measured: " + num(kReynoldsTargetError * 100) +
                                          " % flow error each against Navier-Stokes, docs/reynolds.md)"
                                    : " (--reduced-reynolds-below, --aperture-slope-below)");
  const bool valid = v.reduced_reynolds < re_below && v.slope < slope_below;
  if (o.get("flow") == "reynolds")
    return {"reynolds", std::string(valid ? "applies" : "outside its validity") + " (forced by --flow reynolds; " + est + ")"};
  if (!valid)
    throw InputError(source + ": the local cubic law does not hold here (" + est +
                     "); --flow reynolds forces it");
  return {"reynolds", "applies (auto: " + est + "); override with --flow reynolds"};
}

Decision decide_time_model(double time_step, bool quasi_static_solid) {
  if (time_step > 0)
    return {"time", "BDF2 transient, dt = " + num(time_step) + " s (forced by --time-step)" +
                        (quasi_static_solid ? "; solid velocity (u - u_n)/dt" : "")};
  return {"time", std::string(quasi_static_solid ? "quasi-static: steady fluid around the solid at rest in its deformed "
                                                   "position (" : "steady (") +
                      "auto: every boundary condition is constant in time; override with --time-step DT)"};
}

}  // namespace fracfsi

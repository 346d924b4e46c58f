// Model decisions of solve-fluid and fsi-step (docs/scene-file.md, "Model decisions"): what the scene
// requires, decided from its data, printed and recorded (Run::decide -> provenance model_decisions),
// and every one overridable by a flag.
//   flow   Stokes when the Reynolds estimate Re = rho U w / mu is below --stokes-below (default 1),
//          U from the cubic law U = w^2 dp / (12 mu L), prescribed velocities or the body force;
//          override --flow stokes|navier-stokes|auto (--stokes = --flow stokes); fsi-step's --flow
//          reynolds (the Reynolds pressure on the fractures' faces) is never chosen by auto.
//   time   steady when every boundary condition is constant in time (all the CLI's are) and no
//          --time-step is given; override --time-step DT.
//   solid  rigid (no solid solve, no contact) when every --displace is 0 in all components, every body
//          is held by them, no --traction, and the fluid's load moves the solid by less than
//          --rigid-below (default 1e-6) of the fluid's resolution; override --model-solid
//          elastic|rigid|auto (--rigid = --model-solid rigid).
//   reynolds (solve-reynolds) the local cubic law applies when the reduced Reynolds number Re a/lambda
//          and the rms aperture slope are below 0.1 (literature values); refused (InputError) outside
//          unless --flow reynolds forces it.
//   contact  dual-mortar contact when --contact pairs are given, none otherwise (the elasticity solve
//          alone); override --model-contact none|auto.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/options.hpp"
#include "app/fluid_options.hpp"
#include "mesh/mesh.hpp"
#include "app/solid_options.hpp"

namespace fracfsi {

using Decision = std::pair<std::string, std::string>;  // (what, choice) for Run::decide

// --- flow: Stokes or Navier-Stokes ---------------------------------------------------------------
struct ReynoldsEstimate {
  double reynolds = 0;       // rho U w / mu
  double velocity = 0;       // U, m/s
  double width = 0;          // w, m (channel width / aperture)
  double length = 0;         // L, m (between the pressure boundaries)
  double pressure_drop = 0;  // dp, Pa
  double max_pressure = 0;   // max |p| on the pressure boundaries, Pa
  double stress = 0;         // the fluid's stress scale on a solid: max(|p|, dp, rho U^2, mu U / w), Pa
  std::string velocity_source, width_source;
  std::string text() const;  // "Re = rho U w / mu = ... (U = ... m/s from ..., w = ... m from ...)"
};

// `channel_width` > 0 (--channel-width, the scene's aperture) or 0: from the mesh, the mean open width
// (|fluid| - |solid|) / (L [* depth]) with L and depth the fluid's extents along the flow and across it
// (a box: its height; body-fitted channels and the same channels immersed in a box: the same width).
// `solid_speed`: max |v| of a moving immersed solid (0: at rest).
ReynoldsEstimate estimate_reynolds(const Mesh& fluid, const FluidParameters& prm, const FluidBoundaryConditions& bc,
                                   double channel_width, const Mesh* solid = nullptr, double solid_speed = 0);

// --flow, --stokes-below, --channel-width; with_reynolds (fsi-step): --flow reynolds too.
void declare_flow_model_options(Options& o, bool with_reynolds = false);
// fsi-step --flow reynolds: the Reynolds equation on the contact pairs' fractures (opt-in: --flow auto
// keeps choosing Stokes or Navier-Stokes). UsageError with --stokes.
bool reynolds_flow(const Options& o);
Decision reynolds_flow_decision();  // ("flow", "reynolds (forced by --flow reynolds): ...")
double channel_width_option(const Options& o);  // --channel-width (0: from the mesh)
// Sets setup.prm.stokes from --flow / --stokes / the estimate; returns the decision ("flow", ...).
Decision decide_flow_model(const Options& o, FluidSetup& setup, const ReynoldsEstimate& re);

// --- solid: rigid or elastic; contact or none -----------------------------------------------------
struct RigidEstimate {
  bool held_at_zero = false;  // every --displace 0 in all components, every body held, no traction
  std::string why_not;        // the first condition that fails
  double stress = 0;          // fluid stress scale on the solid, Pa: max(|p|, rho U^2, mu U / w)
  double displacement = 0;    // upper estimate of the fluid-driven displacement, m
  double resolution = 0;      // min(fluid cell diameter, w), m
  double ratio = 0;           // displacement / resolution
};
RigidEstimate estimate_rigid(const Mesh& solid, const solid::SolidSetup& s, const Mesh& fluid,
                             const ReynoldsEstimate& re, bool with_fluid);

void declare_solid_model_options(Options& o);  // --model-solid, --rigid-below, --model-contact
// Returns true for a rigid solid (no solid solve) and the decision ("solid", ...).
bool decide_solid_model(const Options& o, const RigidEstimate& est, Decision& out);
// Drops s.pairs under --model-contact none (or a rigid solid); returns the decision ("contact", ...).
Decision decide_contact_model(const Options& o, solid::SolidSetup& s, bool rigid);

// --- reynolds: the local cubic law's validity (solve-reynolds) -----------------------------------
struct ReynoldsValidity;
// --flow auto|reynolds, --reduced-reynolds-below, --aperture-slope-below (defaults: the measured
// thresholds of reynolds/reynolds_validity.hpp)
void declare_reynolds_model_options(Options& o);
// The decision ("reynolds", ...); InputError naming `source` when outside the thresholds under
// --flow auto.
Decision decide_reynolds_model(const Options& o, const ReynoldsValidity& v, const std::string& source);

// "time": steady or BDF2 (dt > 0), with the reason.
Decision decide_time_model(double time_step, bool quasi_static_solid);

}  // namespace fracfsi

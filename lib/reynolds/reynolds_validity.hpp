// The figures that say whether the Reynolds equation (local cubic law) holds on a solved fracture
// (docs/reynolds.md, "Validity"; the decision is app/model_decisions): the lubrication limit needs
// the reduced Reynolds number Re a/lambda and the aperture slopes small (Zimmerman & Bodvarsson 1996,
// Transp. Porous Media 23:1-30; Oron & Berkowitz 1998, WRR 34(11):2811-2825).
#pragma once

#include <string>

#include "reynolds/fracture_surface.hpp"
#include "reynolds/reynolds_problem.hpp"

namespace fracfsi {

// The thresholds of the decision (app/model_decisions, --reduced-reynolds-below,
// --aperture-slope-below), measured, not guessed: each is where its mechanism's flow-rate error
// |Q_NS / Q_Reynolds - 1| reaches kReynoldsTargetError in a 2D wavy channel, the worst over the
// amplitudes measured (bench/reynolds/validity_sweep.py; docs/reynolds.md, "Validity").
inline constexpr double kReynoldsTargetError = 0.05;  // per mechanism: 10 % for both together
inline constexpr double kApertureSlopeBelow = 0.4;    // rms |grad a|: Stokes sweep
inline constexpr double kReducedReynoldsBelow = 9;    // Re a / lambda: inertial part, Navier-Stokes sweep

struct ReynoldsValidity {
  double reynolds = 0;            // max over open triangles of rho |q| / mu (= rho U a / mu, U = |q| / a)
  double reduced_reynolds = 0;    // max over open triangles of rho |q| a / (mu lambda)
  double correlation_length = 0;  // lambda, m (infinite for a constant aperture)
  double slope = 0;               // rms |grad a| over the open triangles (area weighted)
  std::string length_source;      // where lambda comes from
};

// `correlation_length` > 0: lambda given (synth-fracture's mismatch length); 0: from the field,
// lambda = 2 pi sigma_a / rms|grad a| over the open triangles (the wavelength of a sinusoidal aperture);
// a constant aperture (sigma_a <= 1e-6 of its mean): lambda infinite, Re a/lambda = 0.
ReynoldsValidity reynolds_validity(const FractureSurface& s, const ReynoldsSolution& sol, double density,
                                   double viscosity, double correlation_length);

}  // namespace fracfsi

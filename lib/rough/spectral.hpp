// Synthetic rough fracture surfaces by spectral (Fourier) synthesis, after Glover et al. (1998a,b)
// (the method behind SynFrac; Brown 1995 for the matched/mismatched idea). Method and the exact
// matching function: docs/geometry.md.
//
//   * A self-affine surface has the isotropic power spectrum G(q) ~ q^-(8-2D) (D: fractal dimension,
//     2 < D < 3; Hurst exponent H = 3 - D), i.e. Fourier amplitudes |Z(q)| ~ q^-(4-D). Amplitudes are
//     deterministic, phases random (uniform on [0, 2pi)), as in SynFrac.
//   * Anisotropy ratio R: the spectrum is evaluated at q_e = sqrt((R qx)^2 + qy^2), i.e. the surface is
//     the isotropic one stretched by R along x (R > 1: smoother along x, G(q,0)/G(0,q) = R^-(8-2D)).
//   * Matching: the upper surface has the phases phi_u(q), the lower one
//         psi(q) = phi_u(q) + (1 - gamma(lambda)) * wrap(phi_l(q) - phi_u(q)),   lambda = 1/|q|,
//     phi_l independent of phi_u, wrap into (-pi, pi], and gamma the raised-cosine (Hann) step in
//     wavelength, centred on the mismatch length LM with width the transition length LT:
//         gamma = 0 for lambda <= LM - LT/2, 1 for lambda >= LM + LT/2,
//         gamma = (1 - cos(pi (lambda - LM + LT/2) / LT)) / 2 in between (LT = 0: Brown's sharp switch).
//     Both surfaces have the same amplitudes, so the same standard deviation; the expected coherence
//     of a mode is E[cos((1-gamma) delta)] = sinc((1-gamma) pi) (delta uniform), 1 above and 0 below.
//   * The surfaces are periodic with period (NX dx, NY dy), dx = LX/(NX-1): the grid spans [0,LX]x[0,LY]
//     node to node. Heights are scaled to the requested standard deviation, the mean of the upper one
//     is +A/2 and of the lower one -A/2 (A: mean aperture before clipping).
//   * Deterministic: std::mt19937_64 streams (their output is fixed by the C++ standard), converted to
//     doubles by bit arithmetic (no std::uniform_real_distribution, which is implementation-defined),
//     and kissfft (Eigen's default FFT backend): same seed, same bytes.
#pragma once

#include <cstdint>
#include <vector>

namespace fracfsi::rough {

struct SynthParams {
  double lx = 0.1, ly = 0.1;          // m
  int nx = 256, ny = 256;             // grid nodes
  double fractal_dimension = 2.5;     // 2 < D < 3
  double anisotropy = 1.0;            // R > 0
  double roughness_std = 1e-3;        // m
  double transition_length = 0.01;    // m
  double mismatch_length = 0.01;      // m
  double mean_aperture = 1e-3;        // m
  std::uint64_t seed = 1;             // phases of the upper surface
  std::uint64_t lower_seed = 0;       // independent phases of the lower one (0: use seed); the lower
                                      // stream is seeded with derived_lower_seed(lower_seed)
};

// The raised-cosine matching fraction gamma(lambda) (1: same phases, 0: independent).
double matching_fraction(double wavelength, double mismatch_length, double transition_length);

// The seed of the lower surface's phase stream: a splitmix64 step of `seed` (never equal to it).
std::uint64_t derived_lower_seed(std::uint64_t seed);

struct SurfacePairGrid {
  int nx = 0, ny = 0;
  double dx = 0, dy = 0;
  std::vector<double> upper, lower;  // heights (m) at node i + nx*j, x = i dx, y = j dy
};

// Throws std::invalid_argument naming the parameter if out of range.
void check_params(const SynthParams& p);
SurfacePairGrid synthesize_pair(const SynthParams& p);

struct PairStats {
  double std_upper = 0, std_lower = 0;    // population standard deviations (m)
  double mean_aperture = 0;               // of the clipped aperture max(upper - lower, 0) (m)
  double mean_aperture_unclipped = 0;     // of upper - lower (m)
  double contact_fraction = 0;            // fraction of nodes with upper - lower <= 0
  double clipped_mean_overlap = 0;        // mean of max(lower - upper, 0) over all nodes (m)
};
PairStats pair_stats(const SurfacePairGrid& g);
std::vector<double> clipped_aperture(const SurfacePairGrid& g);

}  // namespace fracfsi::rough

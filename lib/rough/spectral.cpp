#include "rough/spectral.hpp"

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

namespace fracfsi::rough {

namespace {

constexpr double kPi = 3.14159265358979323846;
using cplx = std::complex<double>;

// Uniform double in [0, 1) from the top 53 bits: exact and platform independent.
double unit_double(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

double wrap_pi(double a) {  // into (-pi, pi]
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

// Signed frequency index of DFT bin k of n: 0, 1, ..., ceil(n/2)-1, -floor(n/2), ..., -1.
int signed_bin(int k, int n) { return k <= (n - 1) / 2 ? k : k - n; }

// In-place 2-D inverse DFT (normalised by 1/(nx ny)) of a row-major ny x nx array.
void inverse_fft2(std::vector<cplx>& a, int nx, int ny) {
  Eigen::FFT<double> fft;
  std::vector<cplx> in, out;
  in.resize(nx);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) in[i] = a[i + std::size_t(nx) * j];
    fft.inv(out, in);
    for (int i = 0; i < nx; ++i) a[i + std::size_t(nx) * j] = out[i];
  }
  in.resize(ny);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) in[j] = a[i + std::size_t(nx) * j];
    fft.inv(out, in);
    for (int j = 0; j < ny; ++j) a[i + std::size_t(nx) * j] = out[j];
  }
}

double population_std(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size()));
}

}  // namespace

double matching_fraction(double lambda, double lm, double lt) {
  if (lt <= 0) return lambda >= lm ? 1.0 : 0.0;
  const double a = lm - 0.5 * lt, b = lm + 0.5 * lt;
  if (lambda <= a) return 0.0;
  if (lambda >= b) return 1.0;
  return 0.5 * (1.0 - std::cos(kPi * (lambda - a) / lt));
}

std::uint64_t derived_lower_seed(std::uint64_t seed) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return z == seed ? z + 1 : z;
}

void check_params(const SynthParams& p) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(p.lx > 0) || !(p.ly > 0) || !std::isfinite(p.lx) || !std::isfinite(p.ly)) bad("size: lengths must be positive");
  if (p.nx < 4 || p.ny < 4) bad("grid: at least 4 nodes per direction");
  if (double(p.nx) * p.ny > 1e8) bad("grid: more than 1e8 nodes");
  if (!(p.fractal_dimension > 2.0 && p.fractal_dimension < 3.0)) bad("fractal-dimension: must lie in (2, 3)");
  if (!(p.anisotropy > 0) || !std::isfinite(p.anisotropy)) bad("anisotropy: must be positive");
  if (!(p.roughness_std >= 0) || !std::isfinite(p.roughness_std)) bad("roughness-std: must be >= 0");
  if (!(p.transition_length >= 0) || !std::isfinite(p.transition_length)) bad("transition-length: must be >= 0");
  if (!(p.mismatch_length >= 0) || !std::isfinite(p.mismatch_length)) bad("mismatch-length: must be >= 0");
  if (!std::isfinite(p.mean_aperture)) bad("mean-aperture: must be finite");
}

SurfacePairGrid synthesize_pair(const SynthParams& p) {
  check_params(p);
  const int nx = p.nx, ny = p.ny;
  SurfacePairGrid g;
  g.nx = nx, g.ny = ny;
  g.dx = p.lx / (nx - 1), g.dy = p.ly / (ny - 1);
  const double px = nx * g.dx, py = ny * g.dy;  // periods
  const double beta_half = 4.0 - p.fractal_dimension;  // amplitude exponent
  const std::size_t n = std::size_t(nx) * ny;

  // The lower stream is seeded through splitmix64, so that --lower-seed equal to --seed still gives
  // phases independent of the upper ones.
  std::mt19937_64 gu(p.seed), gl(derived_lower_seed(p.lower_seed ? p.lower_seed : p.seed));
  std::vector<cplx> zu(n, cplx(0, 0)), zl(n, cplx(0, 0));
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      // Draw for every bin in a fixed order, so that the phase of a mode never depends on others.
      const double ru = unit_double(gu), rl = unit_double(gl);
      const int sa = signed_bin(a, nx), sb = signed_bin(b, ny);
      const int ca = (nx - a) % nx, cb = (ny - b) % ny;  // conjugate partner
      const std::size_t k = a + std::size_t(nx) * b, kc = ca + std::size_t(nx) * cb;
      if (k == 0) continue;                                              // mean
      if ((nx % 2 == 0 && a == nx / 2) || (ny % 2 == 0 && b == ny / 2)) continue;  // Nyquist: no real partner
      if (kc < k) continue;                                              // set with its partner
      const double qx = sa / px, qy = sb / py;
      const double qe = std::hypot(p.anisotropy * qx, qy);
      const double amp = std::pow(qe, -beta_half);
      const double lambda = 1.0 / std::hypot(qx, qy);
      const double gamma = matching_fraction(lambda, p.mismatch_length, p.transition_length);
      const double phu = 2 * kPi * ru, phl = 2 * kPi * rl;
      const double psi = phu + (1.0 - gamma) * wrap_pi(phl - phu);
      zu[k] = std::polar(amp, phu);
      zl[k] = std::polar(amp, psi);
      zu[kc] = std::conj(zu[k]);
      zl[kc] = std::conj(zl[k]);
    }
  inverse_fft2(zu, nx, ny);
  inverse_fft2(zl, nx, ny);
  g.upper.resize(n);
  g.lower.resize(n);
  for (std::size_t k = 0; k < n; ++k) g.upper[k] = zu[k].real(), g.lower[k] = zl[k].real();
  // Same amplitudes: the same variance (Parseval); one scale factor keeps the pair's relation.
  const double s = population_std(g.upper);
  const double scale = s > 0 ? p.roughness_std / s : 0.0;
  double mu = 0, ml = 0;
  for (std::size_t k = 0; k < n; ++k) mu += g.upper[k], ml += g.lower[k];
  mu /= double(n), ml /= double(n);
  for (std::size_t k = 0; k < n; ++k) {
    g.upper[k] = (g.upper[k] - mu) * scale + 0.5 * p.mean_aperture;
    g.lower[k] = (g.lower[k] - ml) * scale - 0.5 * p.mean_aperture;
  }
  return g;
}

std::vector<double> clipped_aperture(const SurfacePairGrid& g) {
  std::vector<double> a(g.upper.size());
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::max(0.0, g.upper[k] - g.lower[k]);
  return a;
}

PairStats pair_stats(const SurfacePairGrid& g) {
  PairStats s;
  const std::size_t n = g.upper.size();
  if (n == 0) return s;
  s.std_upper = population_std(g.upper);
  s.std_lower = population_std(g.lower);
  std::size_t contact = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = g.upper[k] - g.lower[k];
    s.mean_aperture_unclipped += d;
    s.mean_aperture += std::max(d, 0.0);
    s.clipped_mean_overlap += std::max(-d, 0.0);
    if (d <= 0) ++contact;
  }
  s.mean_aperture /= double(n);
  s.mean_aperture_unclipped /= double(n);
  s.clipped_mean_overlap /= double(n);
  s.contact_fraction = double(contact) / double(n);
  return s;
}

}  // namespace fracfsi::rough

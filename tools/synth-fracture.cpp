// synth-fracture: a pair of synthetic rough fracture surfaces by spectral synthesis (Glover et al. 1998).
//   synth-fracture --size 0.1,0.1 --grid 256,256 --fractal-dimension 2.5 --seed 7 -o fracture.h5
#include "app/synth_options.hpp"
#include "app/tool.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "io/output_file.hpp"
#include "rough/surface_io.hpp"

using namespace fracfsi;

int main(int argc, char** argv) {
  Options opts("synth-fracture", "[options] -o OUT.h5",
               "Two rough surfaces bounding one fracture, by Fourier synthesis with random phases and a power\n"
               "spectrum ~ q^-(8-2D) (Glover et al. 1998, SynFrac). The surfaces share their phases at\n"
               "wavelengths above the mismatch length and are independent below it, with a raised-cosine\n"
               "transition of width the transition length (docs/geometry.md). Output: the node grid as a 2D\n"
               "quadrilateral mesh with point fields upper, lower (heights, m) and aperture (m, >= 0).");
  opts.option("size", "LX,LY", "surface size in m", "0.1,0.1");
  opts.option("grid", "NX,NY", "grid nodes per direction (spacing LX/(NX-1))", "256,256");
  opts.option("fractal-dimension", "D", "fractal dimension, 2 < D < 3 (Hurst exponent 3-D)", "2.5");
  opts.option("anisotropy", "RATIO", "features RATIO times longer along x than along y (1: isotropic)", "1");
  opts.option("roughness-std", "SIGMA", "standard deviation of each surface in m", "1e-3");
  opts.option("transition-length", "LT", "width in m of the matched-to-mismatched transition", "0.01");
  opts.option("mismatch-length", "LM", "wavelength in m below which the surfaces become independent", "0.01");
  opts.option("mean-aperture", "A", "mean separation of the surfaces in m (before clipping at contact)", "1e-3");
  opts.option("seed", "N", "seed of the upper surface's phases", "1");
  opts.option("lower-seed", "N", "seed of the lower surface's own phases (default: --seed; the lower stream is\n"
              "      seeded through splitmix64, so it never repeats the upper one)");
  opts.epilog("The same --seed with another --lower-seed gives another fracture sharing the upper surface\n"
              "(surf2solid's rough3 scene uses such fractures for the branches).");
  opts.output(true);
  return run_tool(argc, argv, opts, [&](Run& run) {
    run.output();  // checked before any work
    // 1. Parse the synthesis parameters.
    rough::SynthParams p = rough::synth_params_from_options(opts);
    // 2. Synthesize the pair and its clipped aperture.
    rough::SurfacePairGrid g = rough::synthesize_pair(p);
    rough::PairStats st = rough::pair_stats(g);
    run.decide("aperture", rough::clipping_note(st));
    // 3. Write grid mesh, fields, results and the synthesis parameters.
    OutputFile& out = run.open(opts.output_path());
    rough::write_surface_pair(out.h5(), p, g, st);
    run.commit();
    run.summary = rough::pair_summary(opts.output_path(), g, st);
  });
}

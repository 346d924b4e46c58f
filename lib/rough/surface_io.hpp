// Fracture surfaces in and out: the synth-fracture HDF5 output (a 2D quadrilateral grid mesh with
// point fields upper, lower, aperture; /results; /surface attributes) and the surface inputs of
// surf2solid (docs/geometry.md, "Inputs").
#pragma once

#include <string>

#include "io/h5file.hpp"
#include "rough/heightfield.hpp"
#include "rough/spectral.hpp"

namespace fracfsi::rough {

// Mesh, fields, results and the /surface attribute group.
void write_surface_pair(h5::File& f, const SynthParams& p, const SurfacePairGrid& g, const PairStats& st);
std::string clipping_note(const PairStats& st);
std::string pair_summary(const std::string& path, const SurfacePairGrid& g, const PairStats& st);

// The two walls of one fracture.
struct FracturePair {
  Heightfield upper, lower;
  std::string source;
};

// A fracture given on the command line as
//   FILE.h5                   a synth-fracture output (fields upper, lower);
//   FILE.csv|.txt|.xyz|.dat   text with 4 numbers a line: x, y, z_upper, z_lower;
//   UPPER,LOWER               two single surfaces, each a text file with x, y, z a line, an STL
//                             (ASCII or binary) or a PLY (ASCII or binary little-endian) surface.
// Text files: numbers separated by commas, semicolons or white space; lines starting with '#' and
// lines that do not start with a number (headers) are skipped. `scale` multiplies the coordinates
// of text, STL and PLY inputs (1e-3 for millimetres); HDF5 inputs are SI already.
FracturePair read_fracture(const std::string& spec, double scale);

// One surface from a text point file, STL or PLY (by extension).
Heightfield read_surface(const std::string& path, double scale);

}  // namespace fracfsi::rough

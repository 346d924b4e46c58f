// Mesh-level conservation: the intersection measures of all cell pairs of two meshes add up to
// the measure of the overlap region computed independently, for every pair type
// (tri-tri, tri-quad, quad-quad, tet-tet, tet-hex, hex-hex) and many relative placements.
#include <gtest/gtest.h>

#include <cmath>

#include "test_geom_util.hpp"

using namespace geomtest;

namespace {

// The brief asks for 1e-12; the kernels reach ~1e-15, and 1e-13 catches e.g. dropped genuine
// slivers of offset meshes (which cost ~1e-13 on these meshes before it was fixed).
constexpr double kTol = 1e-13;

struct Kind {
  bool a_simplex, b_simplex;
  const char* name;
};
const Kind kKinds2[] = {{true, true, "tri-tri"}, {true, false, "tri-quad"}, {false, false, "quad-quad"}};
const Kind kKinds3[] = {{true, true, "tet-tet"}, {true, false, "tet-hex"}, {false, false, "hex-hex"}};

double box_overlap(std::array<double, 3> alo, std::array<double, 3> ahi, std::array<double, 3> blo,
                   std::array<double, 3> bhi, int dim) {
  double v = 1;
  for (int d = 0; d < dim; ++d) v *= overlap1d(alo[d], ahi[d], blo[d], bhi[d]);
  return v;
}

void expect_rel(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, kTol * std::abs(want)) << what << ": rel err " << (got - want) / want;
}

}  // namespace

TEST(GeomMeshOverlap, Coincident) {
  for (const Kind& k : kKinds2) {
    const Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {6, 5, 1}, k.a_simplex);
    const Mesh b = box(2, {0, 0, 0}, {1, 1, 0}, {6, 5, 1}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
  }
  for (const Kind& k : kKinds3) {
    const Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 4, 3}, k.a_simplex);
    const Mesh b = box(3, {0, 0, 0}, {1, 1, 1}, {3, 4, 3}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
    expect_rel(mesh_overlap(b, a), 1.0, std::string(k.name) + " swapped");
  }
}

TEST(GeomMeshOverlap, OffsetByHalfACellAndDifferentResolution) {
  for (const Kind& k : kKinds2) {
    const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 0}, blo{1.0 / 14, -1.0 / 10, 0}, bhi{1.2, 0.85, 0};
    const Mesh a = box(2, alo, ahi, {7, 5, 1}, k.a_simplex);
    const Mesh b = box(2, blo, bhi, {9, 6, 1}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), box_overlap(alo, ahi, blo, bhi, 2), k.name);
  }
  for (const Kind& k : kKinds3) {
    const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 1}, blo{1.0 / 8, -1.0 / 6, 0.1}, bhi{1.3, 0.9, 1.2};
    const Mesh a = box(3, alo, ahi, {4, 3, 4}, k.a_simplex);
    const Mesh b = box(3, blo, bhi, {5, 4, 3}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), box_overlap(alo, ahi, blo, bhi, 3), k.name);
  }
}

TEST(GeomMeshOverlap, ShiftedBy1e14) {
  for (const Kind& k : kKinds2) {
    const Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {6, 6, 1}, k.a_simplex);
    Mesh b = box(2, {0, 0, 0}, {1, 1, 0}, {6, 6, 1}, k.b_simplex);
    shift(b, {1e-14, -1e-14, 0});
    expect_rel(mesh_overlap(a, b), (1 - 1e-14) * (1 - 1e-14), k.name);
  }
  for (const Kind& k : kKinds3) {
    const Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, k.a_simplex);
    Mesh b = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, k.b_simplex);
    shift(b, {1e-14, -1e-14, 1e-14});
    expect_rel(mesh_overlap(a, b), std::pow(1 - 1e-14, 3), k.name);
  }
}

TEST(GeomMeshOverlap, ShiftedBy1e14FineMeshes) {
  // h = 1/40 (2D), 1/8 (3D): the 1e-14 slivers between neighbours are 4e-13 (1e-13) of a cell
  // and must be kept, not dropped as round-off
  for (const Kind& k : kKinds2) {
    const Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {40, 40, 1}, k.a_simplex);
    Mesh b = box(2, {0, 0, 0}, {1, 1, 0}, {40, 40, 1}, k.b_simplex);
    shift(b, {1e-14, 1e-14, 0});
    expect_rel(mesh_overlap(a, b), (1 - 1e-14) * (1 - 1e-14), k.name);
  }
  for (const Kind& k : kKinds3) {
    const Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {8, 8, 8}, k.a_simplex);
    Mesh b = box(3, {0, 0, 0}, {1, 1, 1}, {8, 8, 8}, k.b_simplex);
    shift(b, {-1e-14, 1e-14, 1e-14});
    expect_rel(mesh_overlap(a, b), std::pow(1 - 1e-14, 3), k.name);
  }
}

TEST(GeomMeshOverlap, Rotated45DegreesOctagon) {
  // concentric unit squares / cubes, one rotated by 45 degrees about the (z) axis through the
  // centre: the overlap is a regular octagon (prism) of area 2 (sqrt 2 - 1)
  const double oct = 2 * (std::sqrt(2.0) - 1);
  for (const Kind& k : kKinds2) {
    Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {6, 6, 1}, k.a_simplex);
    rotate(a, {0.5, 0.5, 0}, {0, 0, 1}, M_PI / 4);
    const Mesh b = box(2, {0, 0, 0}, {1, 1, 0}, {7, 5, 1}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), oct, k.name);
  }
  for (const Kind& k : kKinds3) {
    Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, k.a_simplex);
    rotate(a, {0.5, 0.5, 0.5}, {0, 0, 1}, M_PI / 4);
    const Mesh b = box(3, {0, 0, 0}, {1, 1, 1}, {4, 3, 2}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), oct, k.name);
  }
}

TEST(GeomMeshOverlap, ObliqueRotationInsideLargerBox) {
  // arbitrary rotation; the rotated mesh lies inside the other mesh: overlap = its measure
  for (const Kind& k : kKinds2) {
    Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {5, 6, 1}, k.a_simplex);
    rotate(a, {0.5, 0.5, 0}, {0, 0, 1}, 0.3);
    const Mesh b = box(2, {-0.3, -0.3, 0}, {1.3, 1.3, 0}, {7, 8, 1}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
  }
  for (const Kind& k : kKinds3) {
    Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, k.a_simplex);
    rotate(a, {0.5, 0.5, 0.5}, {1, 2, 3}, 0.7);
    const Mesh b = box(3, {-0.4, -0.4, -0.4}, {1.4, 1.4, 1.4}, {4, 5, 4}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
  }
}

TEST(GeomMeshOverlap, PerturbedInteriorNodes) {
  // perturbed interior nodes keep the union of the cells; warped hexes use the 24-tet split
  for (const Kind& k : kKinds2) {
    const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 0}, blo{0.05, -0.1, 0}, bhi{0.9, 1.2, 0};
    Mesh a = box(2, alo, ahi, {7, 6, 1}, k.a_simplex);
    Mesh b = box(2, blo, bhi, {5, 8, 1}, k.b_simplex);
    perturb_interior(a, alo, ahi, 0.2 / 7, 1);
    perturb_interior(b, blo, bhi, 0.2 / 8, 2);
    expect_rel(mesh_overlap(a, b), box_overlap(alo, ahi, blo, bhi, 2), k.name);
  }
  for (const Kind& k : kKinds3) {
    const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 1}, blo{0.05, -0.1, 0.15}, bhi{0.9, 1.2, 1.1};
    Mesh a = box(3, alo, ahi, {4, 3, 4}, k.a_simplex);
    Mesh b = box(3, blo, bhi, {3, 4, 3}, k.b_simplex);
    perturb_interior(a, alo, ahi, 0.12 / 4, 3);
    perturb_interior(b, blo, bhi, 0.12 / 4, 4);
    expect_rel(mesh_overlap(a, b), box_overlap(alo, ahi, blo, bhi, 3), k.name);
  }
}

TEST(GeomMeshOverlap, PerturbedAndRotated) {
  // perturbed mesh rotated inside a larger one: overlap = its (perturbation-invariant) measure
  for (const Kind& k : kKinds3) {
    Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, k.a_simplex);
    perturb_interior(a, {0, 0, 0}, {1, 1, 1}, 0.04, 5);
    rotate(a, {0.5, 0.5, 0.5}, {-1, 1, 2}, 1.1);
    Mesh b = box(3, {-0.4, -0.4, -0.4}, {1.4, 1.4, 1.4}, {4, 4, 5}, k.b_simplex);
    perturb_interior(b, {-0.4, -0.4, -0.4}, {1.4, 1.4, 1.4}, 0.05, 6);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
  }
}

TEST(GeomMeshOverlap, Split24MatchesPlanarPathForAffineHexes) {
  // forcing the 24-tet decomposition on affine hexes changes nothing
  const std::array<double, 3> alo{0, 0, 0}, ahi{1, 1, 1}, blo{0.1, 0.2, -0.1}, bhi{1.1, 0.9, 0.8};
  Mesh a = box(3, alo, ahi, {3, 3, 3}, true);
  rotate(a, {0.5, 0.5, 0.5}, {0, 1, 1}, 0.2);
  const Mesh b = box(3, blo, bhi, {3, 4, 3}, false);
  const double planar = mesh_overlap(a, b, HexMode::Auto), split = mesh_overlap(a, b, HexMode::Split24);
  EXPECT_NEAR(planar, split, kTol * planar);
}

TEST(GeomMeshOverlap, SharedCoplanarFacesBetweenMeshes) {
  // meshes that only touch along a common face: total overlap zero (and no negative pieces)
  for (const Kind& k : kKinds3) {
    const Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, k.a_simplex);
    const Mesh b = box(3, {1, 0, 0}, {2, 1, 1}, {2, 3, 4}, k.b_simplex);
    const double v = mesh_overlap(a, b);
    EXPECT_GE(v, 0.0) << k.name;
    EXPECT_LT(v, 1e-15) << k.name;
  }
  for (const Kind& k : kKinds2) {
    const Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {3, 3, 1}, k.a_simplex);
    const Mesh b = box(2, {0, 1, 0}, {1, 2, 0}, {4, 3, 1}, k.b_simplex);
    const double v = mesh_overlap(a, b);
    EXPECT_GE(v, 0.0) << k.name;
    EXPECT_LT(v, 1e-15) << k.name;
  }
}

TEST(GeomMeshOverlap, NodesOfOneMeshOnFacesOfTheOther) {
  // a mesh with twice the resolution: all its nodes lie on nodes/edges/faces of the coarse one
  for (const Kind& k : kKinds3) {
    const Mesh a = box(3, {0, 0, 0}, {1, 1, 1}, {2, 2, 2}, k.a_simplex);
    const Mesh b = box(3, {0, 0, 0}, {1, 1, 1}, {4, 4, 4}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
  }
  for (const Kind& k : kKinds2) {
    const Mesh a = box(2, {0, 0, 0}, {1, 1, 0}, {3, 3, 1}, k.a_simplex);
    const Mesh b = box(2, {0, 0, 0}, {1, 1, 0}, {6, 9, 1}, k.b_simplex);
    expect_rel(mesh_overlap(a, b), 1.0, k.name);
  }
}

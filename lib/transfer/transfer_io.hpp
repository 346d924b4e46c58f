// Writing transfer operators and their diagnostics into the HDF5 contract (assemble-transfer)
// and reading them back (solve-fluid --transfer, refine-by-indicator).
#pragma once

#include <string>

#include "io/h5file.hpp"
#include "transfer/mortar.hpp"
#include "transfer/transfer.hpp"

namespace fracfsi {

struct SpaceNames {
  std::string src, dst;  // e.g. "solid.h5:P1:region top"
};

// Operators B, D (and T for dual), point field `covered` on the destination mesh, results
// /results/transfer/{candidate_pairs, intersecting_pairs, overlap_measure, seconds_*}.
void write_transfer(h5::File& f, const TransferOperator& op, const SpaceNames& names);
// Mortar operators with global node numbering (rows: destination = non-mortar mesh nodes,
// columns: source = mortar mesh nodes), fields `gap`, `normal`, `nonmortar` on the non-mortar mesh.
void write_mortar(h5::File& f, const MortarOperator& op, Index rows, Index cols, int dim, const SpaceNames& names);

// Reads B, D, T of an assemble-transfer output back into a TransferOperator.
TransferOperator read_transfer(const h5::File& f);

}  // namespace fracfsi

// Per-cell data of the source mesh of a volume transfer (location, node coordinates, evaluator
// with its affine inverse map, and in 3D the cell's single convex piece), built once and reused by
// the neighbouring destination cells that see the same source cell: a direct-mapped cache of
// fixed size (kSlots entries, ~4 MB), so memory does not grow with the mesh.
#pragma once

#include <memory>
#include <vector>

#include "fe/geometry.hpp"
#include "geom/cell_intersect.hpp"
#include "mesh/mesh.hpp"
#include "transfer/cell_evaluator.hpp"

namespace fracfsi {

struct SourceCell {
  Index id = -1;
  const CellBlock* block = nullptr;
  Index row = 0;
  NodeCoords X;
  CellEvaluator ev;
  // 3D: 0 = degenerate (no piece), 1 = one convex piece in `piece`, 2 = several (see pieces3()).
  int npieces = 0;
  geom::ConvexPiece3 piece;
};

class SourceCellCache {
 public:
  static constexpr std::size_t kSlots = 4096;
  explicit SourceCellCache(const Mesh& m) : m_(m), slots_(kSlots), full_(std::make_unique<geom::CellPieces3>()) {}

  const SourceCell& get(Index id) {
    SourceCell& s = slots_[std::size_t(id) % kSlots];
    if (s.id == id) return s;
    const auto [b, r] = m_.locate_cell(id);
    s.id = id;
    s.block = &m_.cells[std::size_t(b)];
    s.row = r;
    s.X = cell_coordinates(m_, *s.block, r);
    s.ev.reinit(s.block->type, s.X);
    s.npieces = 0;
    if (m_.dim == 3) {
      geom::cell_pieces(m_, id, *full_);
      full_id_ = id;
      s.npieces = full_->n == 0 ? 0 : (full_->n == 1 && !full_->split ? 1 : 2);
      if (s.npieces == 1) s.piece = full_->p[0];
    }
    return s;
  }
  // All convex pieces of a 3D cell (for npieces == 2): rebuilt unless it was the last one built.
  const geom::CellPieces3& pieces3(Index id) {
    if (full_id_ != id) geom::cell_pieces(m_, id, *full_), full_id_ = id;
    return *full_;
  }

 private:
  const Mesh& m_;
  std::vector<SourceCell> slots_;
  std::unique_ptr<geom::CellPieces3> full_;
  Index full_id_ = -1;
};

}  // namespace fracfsi

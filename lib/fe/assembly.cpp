#include "fe/assembly.hpp"

#include <map>
#include <stdexcept>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "mesh/lookup.hpp"
#include "mesh/partition.hpp"

namespace fracfsi {

namespace {

std::vector<ElementSet> group_by_block(const Mesh& mesh, const std::vector<CellBlock>& blocks,
                                       const std::vector<Index>& ids, bool facets) {
  std::map<int, std::vector<Index>> rows;
  for (Index id : ids) {
    const auto [b, r] = facets ? mesh.locate_facet(id) : mesh.locate_cell(id);
    rows[b].push_back(r);
  }
  std::vector<ElementSet> sets;
  for (auto& [b, r] : rows) {
    if (!facets && cell_dim(blocks[b].type) != mesh.dim) continue;
    sets.push_back({&blocks[b], std::move(r)});
  }
  return sets;
}

void check_components(const AssemblyOptions& opt) {
  if (opt.components < 1) throw std::invalid_argument("assembly: components must be >= 1");
}

void matrix_loop(SparseMatrix& A, const Mesh& mesh, const std::vector<ElementSet>& sets,
                 const MatrixKernel& kernel, const AssemblyOptions& opt) {
  check_components(opt);
  const Index n = mesh.num_points() * opt.components;
  if (A.rows() != n || A.cols() != n) throw std::invalid_argument("assembly: matrix has the wrong size");
  Eigen::MatrixXd Ke;
  std::vector<Index> dofs;
  for (const ElementSet& s : sets) {
    ElementValues ev(mesh, *s.block, opt.order);
    const int m = ev.num_nodes() * opt.components;
    for (Index r : s.rows) {
      ev.reinit(r);
      Ke.setZero(m, m);
      kernel(ev, Ke);
      element_dofs(*s.block, r, opt.components, dofs);
      add_element_matrix(A, dofs, Ke);
    }
  }
}

Vector vector_loop(const Mesh& mesh, const std::vector<ElementSet>& sets, const VectorKernel& kernel,
                   const AssemblyOptions& opt) {
  check_components(opt);
  Vector b = Vector::Zero(mesh.num_points() * opt.components);
  Eigen::VectorXd Fe;
  std::vector<Index> dofs;
  for (const ElementSet& s : sets) {
    ElementValues ev(mesh, *s.block, opt.order);
    const int m = ev.num_nodes() * opt.components;
    for (Index r : s.rows) {
      ev.reinit(r);
      Fe.setZero(m);
      kernel(ev, Fe);
      element_dofs(*s.block, r, opt.components, dofs);
      add_element_vector(b, dofs, Fe);
    }
  }
  return b;
}

}  // namespace

std::vector<ElementSet> cell_sets(const Mesh& mesh, const std::string& region) {
  if (region.empty()) {
    std::vector<ElementSet> sets;
    for (const CellBlock& b : mesh.cells) {
      if (cell_dim(b.type) != mesh.dim) continue;
      ElementSet s{&b, std::vector<Index>(b.size())};
      for (Index r = 0; r < b.size(); ++r) s.rows[r] = r;
      sets.push_back(std::move(s));
    }
    return sets;
  }
  return group_by_block(mesh, mesh.cells, region_cells(mesh, region), false);
}

std::vector<ElementSet> part_cell_sets(const Mesh& mesh, const std::vector<int>& cell_part, int part) {
  if (Index(cell_part.size()) != mesh.num_cells()) throw std::invalid_argument("part_cell_sets: one part per cell");
  std::vector<Index> ids;
  for (Index id = 0; id < Index(cell_part.size()); ++id)
    if (cell_part[size_t(id)] == part) ids.push_back(id);
  return group_by_block(mesh, mesh.cells, ids, false);
}

std::vector<ElementSet> boundary_sets(const Mesh& mesh, const std::string& boundary) {
  return group_by_block(mesh, mesh.facets, boundary_facets(mesh, boundary), true);
}

void for_each_element(const Mesh& mesh, const std::vector<ElementSet>& sets, int order, const CellVisitor& visit) {
  for (const ElementSet& s : sets) {
    ElementValues ev(mesh, *s.block, order);
    for (Index r : s.rows) {
      ev.reinit(r);
      visit(ev);
    }
  }
}

SparseMatrix sparsity_pattern(const Mesh& mesh, const AssemblyOptions& opt) {
  check_components(opt);
  return sparsity_pattern(mesh.num_points(), opt.components, cell_sets(mesh, opt.region));
}

void add_matrix(SparseMatrix& A, const Mesh& mesh, const MatrixKernel& kernel, const AssemblyOptions& opt) {
  matrix_loop(A, mesh, cell_sets(mesh, opt.region), kernel, opt);
}

SparseMatrix assemble_matrix(const Mesh& mesh, const MatrixKernel& kernel, const AssemblyOptions& opt) {
  check_components(opt);
  const auto sets = cell_sets(mesh, opt.region);
  SparseMatrix A = sparsity_pattern(mesh.num_points(), opt.components, sets);
  if (opt.distribute && mpi_size() > 1) {
    const MeshPartition part = partition_mesh(mesh, mpi_size());
    std::vector<int> cell_part = part.cell_part;
    if (!opt.region.empty()) {  // cells outside the region belong to no rank
      std::vector<int> keep(cell_part.size(), -1);
      for (Index id : mesh.regions.at(opt.region)) keep[size_t(id)] = cell_part[size_t(id)];
      cell_part.swap(keep);
    }
    matrix_loop(A, mesh, part_cell_sets(mesh, cell_part, mpi_rank()), kernel, opt);
    mpi_sum(A.valuePtr(), size_t(A.nonZeros()));
    return A;
  }
  matrix_loop(A, mesh, sets, kernel, opt);
  return A;
}

Vector assemble_vector(const Mesh& mesh, const VectorKernel& kernel, const AssemblyOptions& opt) {
  return vector_loop(mesh, cell_sets(mesh, opt.region), kernel, opt);
}

SparseMatrix assemble_boundary_matrix(const Mesh& mesh, const std::string& boundary, const MatrixKernel& kernel,
                                      const AssemblyOptions& opt) {
  check_components(opt);
  const auto sets = boundary_sets(mesh, boundary);
  SparseMatrix A = sparsity_pattern(mesh.num_points(), opt.components, sets);
  matrix_loop(A, mesh, sets, kernel, opt);
  return A;
}

Vector assemble_boundary_vector(const Mesh& mesh, const std::string& boundary, const VectorKernel& kernel,
                                const AssemblyOptions& opt) {
  return vector_loop(mesh, boundary_sets(mesh, boundary), kernel, opt);
}

// --- standard operators ---

SparseMatrix mass_matrix(const Mesh& mesh, const AssemblyOptions& opt) {
  const int nc = opt.components;
  return assemble_matrix(
      mesh,
      [nc](const ElementValues& ev, Eigen::MatrixXd& Ke) {
        const int nn = ev.num_nodes();
        for (int q = 0; q < ev.num_points(); ++q)
          for (int a = 0; a < nn; ++a)
            for (int b = 0; b < nn; ++b) {
              const double v = ev.N(q, a) * ev.N(q, b) * ev.JxW(q);
              for (int c = 0; c < nc; ++c) Ke(a * nc + c, b * nc + c) += v;
            }
      },
      opt);
}

SparseMatrix stiffness_matrix(const Mesh& mesh, const AssemblyOptions& opt) {
  const int nc = opt.components;
  return assemble_matrix(
      mesh,
      [nc](const ElementValues& ev, Eigen::MatrixXd& Ke) {
        const int nn = ev.num_nodes();
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCellNodes, kMaxCellNodes> K;
        K.setZero(nn, nn);
        for (int q = 0; q < ev.num_points(); ++q) K.noalias() += ev.JxW(q) * ev.grad(q) * ev.grad(q).transpose();
        for (int a = 0; a < nn; ++a)
          for (int b = 0; b < nn; ++b)
            for (int c = 0; c < nc; ++c) Ke(a * nc + c, b * nc + c) = K(a, b);
      },
      opt);
}

Vector load_vector(const Mesh& mesh, const ScalarFunction& f, const AssemblyOptions& opt) {
  if (opt.components != 1) throw std::invalid_argument("load_vector: scalar load needs components == 1");
  return assemble_vector(
      mesh,
      [&f](const ElementValues& ev, Eigen::VectorXd& Fe) {
        for (int q = 0; q < ev.num_points(); ++q) {
          const double fq = f(ev.point(q)) * ev.JxW(q);
          for (int a = 0; a < ev.num_nodes(); ++a) Fe[a] += fq * ev.N(q, a);
        }
      },
      opt);
}

Vector vector_load_vector(const Mesh& mesh, const VectorFunction& f, const AssemblyOptions& opt) {
  const int nc = opt.components;
  if (nc > 3) throw std::invalid_argument("vector_load_vector: at most 3 components");
  return assemble_vector(
      mesh,
      [&f, nc](const ElementValues& ev, Eigen::VectorXd& Fe) {
        for (int q = 0; q < ev.num_points(); ++q) {
          const Eigen::Vector3d fq = f(ev.point(q)) * ev.JxW(q);
          for (int a = 0; a < ev.num_nodes(); ++a)
            for (int c = 0; c < nc; ++c) Fe[a * nc + c] += fq[c] * ev.N(q, a);
        }
      },
      opt);
}

Vector boundary_load_vector(const Mesh& mesh, const std::string& boundary, const ScalarFunction& g,
                            const AssemblyOptions& opt) {
  if (opt.components != 1) throw std::invalid_argument("boundary_load_vector: needs components == 1");
  return assemble_boundary_vector(
      mesh, boundary,
      [&g](const ElementValues& ev, Eigen::VectorXd& Fe) {
        for (int q = 0; q < ev.num_points(); ++q) {
          const double gq = g(ev.point(q)) * ev.JxW(q);
          for (int a = 0; a < ev.num_nodes(); ++a) Fe[a] += gq * ev.N(q, a);
        }
      },
      opt);
}

Vector boundary_traction_vector(const Mesh& mesh, const std::string& boundary, const TractionFunction& t,
                                const AssemblyOptions& opt) {
  const int nc = opt.components;
  if (nc > 3) throw std::invalid_argument("boundary_traction_vector: at most 3 components");
  return assemble_boundary_vector(
      mesh, boundary,
      [&t, nc](const ElementValues& ev, Eigen::VectorXd& Fe) {
        for (int q = 0; q < ev.num_points(); ++q) {
          const Eigen::Vector3d tq = t(ev.point(q), ev.normal(q)) * ev.JxW(q);
          for (int a = 0; a < ev.num_nodes(); ++a)
            for (int c = 0; c < nc; ++c) Fe[a * nc + c] += tq[c] * ev.N(q, a);
        }
      },
      opt);
}

}  // namespace fracfsi

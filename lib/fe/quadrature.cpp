#include "fe/quadrature.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace fracfsi {

void gauss_jacobi(int n, int alpha, std::vector<double>& t, std::vector<double>& w) {
  if (n < 1) throw std::invalid_argument("gauss_jacobi: need n >= 1");
  if (alpha < 0) throw std::invalid_argument("gauss_jacobi: need alpha >= 0");
  // Jacobi matrix of the monic Jacobi polynomials P^(a,0) on [-1,1].
  const double a = alpha, b = 0;
  Eigen::VectorXd diag(n), sub(std::max(n - 1, 0));
  for (int k = 0; k < n; ++k) {
    const double s = 2.0 * k + a + b;
    diag[k] = (k == 0) ? (b - a) / (a + b + 2) : (b * b - a * a) / (s * (s + 2));
    if (k >= 1) {
      const double beta = 4.0 * k * (k + a) * (k + b) * (k + a + b) / (s * s * (s + 1) * (s - 1));
      sub[k - 1] = std::sqrt(beta);
    }
  }
  const double mu0 = std::pow(2.0, a + 1) / (a + 1);  // int_{-1}^{1} (1-x)^a dx
  t.resize(n);
  w.resize(n);
  if (n == 1) {
    t[0] = diag[0];
    w[0] = mu0;
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
    es.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
    for (int i = 0; i < n; ++i) {
      t[i] = es.eigenvalues()[i];
      w[i] = mu0 * es.eigenvectors()(0, i) * es.eigenvectors()(0, i);
    }
  }
  // [-1,1] -> [0,1]: t = (1+x)/2, (1-x)^a dx = 2^(a+1) (1-t)^a dt.
  const double scale = std::pow(2.0, a + 1);
  for (int i = 0; i < n; ++i) {
    t[i] = 0.5 * (1.0 + t[i]);
    w[i] /= scale;
  }
}

double reference_measure(CellType type) {
  switch (type) {
    case CellType::Vertex:
    case CellType::Line:
    case CellType::Quadrilateral:
    case CellType::Hexahedron: return 1.0;
    case CellType::Triangle: return 0.5;
    case CellType::Tetrahedron: return 1.0 / 6.0;
  }
  return 0;
}

static QuadratureRule build_rule(CellType type, int order) {
  if (order < 0 || order > kMaxQuadratureOrder)
    throw std::invalid_argument("quadrature rule: order " + std::to_string(order) +
                                " outside [0, " + std::to_string(kMaxQuadratureOrder) + "]");
  QuadratureRule r;
  r.type = type;
  r.order = order;
  const int n = order / 2 + 1;  // ceil((order+1)/2) points per direction, exact for degree 2n-1
  std::vector<double> t0, w0, t1, w1, t2, w2;
  gauss_jacobi(n, 0, t0, w0);
  auto resize = [&r](Index m) {
    r.points = Points::Zero(m, 3);
    r.weights.resize(m);
  };
  Index q = 0;
  switch (type) {
    case CellType::Vertex:
      resize(1);
      r.weights[0] = 1.0;
      break;
    case CellType::Line:
      resize(n);
      for (int i = 0; i < n; ++i, ++q) {
        r.points(q, 0) = t0[i];
        r.weights[q] = w0[i];
      }
      break;
    case CellType::Quadrilateral:
      resize(n * n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i, ++q) {
          r.points.row(q) << t0[i], t0[j], 0;
          r.weights[q] = w0[i] * w0[j];
        }
      break;
    case CellType::Hexahedron:
      resize(n * n * n);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i, ++q) {
            r.points.row(q) << t0[i], t0[j], t0[k];
            r.weights[q] = w0[i] * w0[j] * w0[k];
          }
      break;
    case CellType::Triangle:
      // x = u (1-v), y = v, dx dy = (1-v) du dv; the (1-v) goes into the Jacobi weight.
      gauss_jacobi(n, 1, t1, w1);
      resize(n * n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i, ++q) {
          r.points.row(q) << t0[i] * (1 - t1[j]), t1[j], 0;
          r.weights[q] = w0[i] * w1[j];
        }
      break;
    case CellType::Tetrahedron:
      // x = u (1-v)(1-w), y = v (1-w), z = w, dx dy dz = (1-v)(1-w)^2 du dv dw.
      gauss_jacobi(n, 1, t1, w1);
      gauss_jacobi(n, 2, t2, w2);
      resize(n * n * n);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i, ++q) {
            r.points.row(q) << t0[i] * (1 - t1[j]) * (1 - t2[k]), t1[j] * (1 - t2[k]), t2[k];
            r.weights[q] = w0[i] * w1[j] * w2[k];
          }
      break;
  }
  return r;
}

// Rules are built once per (type, order) (Golub-Welsch eigen-solves are not free) and copied out.
QuadratureRule rule(CellType type, int order) {
  static std::mutex lock;
  static std::map<std::pair<int, int>, QuadratureRule> cache;
  const std::pair<int, int> key{int(type), order};
  std::lock_guard<std::mutex> guard(lock);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, build_rule(type, order)).first;
  return it->second;
}

}  // namespace fracfsi

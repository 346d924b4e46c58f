#include "fe/error_norms.hpp"

#include <cmath>
#include <stdexcept>

#include "fe/assembly.hpp"

namespace fracfsi {

namespace {

void check(const Mesh& mesh, const Vector& uh, int components) {
  if (components < 1 || components > 3) throw std::invalid_argument("error norm: 1..3 components");
  if (uh.size() != mesh.num_points() * components)
    throw std::invalid_argument("error norm: vector size " + std::to_string(uh.size()) + " != " +
                                std::to_string(mesh.num_points() * components));
}

// |v_0..v_{d-1}|^2
double squared_norm(const Eigen::Vector3d& v, int d) {
  double s = 0;
  for (int i = 0; i < d; ++i) s += v[i] * v[i];
  return s;
}

}  // namespace

double l2_error(const Mesh& mesh, const Vector& uh, const ScalarFunction& u, int order) {
  check(mesh, uh, 1);
  double s = 0;
  for_each_element(mesh, cell_sets(mesh), order, [&](const ElementValues& ev) {
    for (int q = 0; q < ev.num_points(); ++q) {
      const double e = u(ev.point(q)) - ev.value(uh, q);
      s += e * e * ev.JxW(q);
    }
  });
  return std::sqrt(s);
}

double h1_seminorm_error(const Mesh& mesh, const Vector& uh, const GradientFunction& grad_u, int order) {
  check(mesh, uh, 1);
  const int d = mesh.dim;
  double s = 0;
  for_each_element(mesh, cell_sets(mesh), order, [&](const ElementValues& ev) {
    for (int q = 0; q < ev.num_points(); ++q)
      s += squared_norm(grad_u(ev.point(q)) - ev.gradient(uh, q), d) * ev.JxW(q);
  });
  return std::sqrt(s);
}

double l2_error_vector(const Mesh& mesh, const Vector& uh, const VectorFunction& u, int components, int order) {
  check(mesh, uh, components);
  double s = 0;
  for_each_element(mesh, cell_sets(mesh), order, [&](const ElementValues& ev) {
    for (int q = 0; q < ev.num_points(); ++q) {
      const Eigen::Vector3d uq = u(ev.point(q));
      for (int c = 0; c < components; ++c) {
        const double e = uq[c] - ev.value(uh, q, components, c);
        s += e * e * ev.JxW(q);
      }
    }
  });
  return std::sqrt(s);
}

double h1_seminorm_error_vector(const Mesh& mesh, const Vector& uh, const TensorFunction& grad_u, int components,
                                int order) {
  check(mesh, uh, components);
  const int d = mesh.dim;
  double s = 0;
  for_each_element(mesh, cell_sets(mesh), order, [&](const ElementValues& ev) {
    for (int q = 0; q < ev.num_points(); ++q) {
      const Eigen::Matrix3d G = grad_u(ev.point(q));
      for (int c = 0; c < components; ++c)
        s += squared_norm(G.row(c).transpose() - ev.gradient(uh, q, components, c), d) * ev.JxW(q);
    }
  });
  return std::sqrt(s);
}

}  // namespace fracfsi

// Errors of an FE function (nodal values, interleaved dof = node * components + comp) against an
// exact solution, by quadrature of degree `order` over all cells of dimension mesh.dim:
//   L2:  ( int |u - u_h|^2 )^1/2        H1 seminorm:  ( int |grad u - grad u_h|^2 )^1/2
#pragma once

#include "fe/functions.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

double l2_error(const Mesh& mesh, const Vector& uh, const ScalarFunction& u, int order = 6);
double h1_seminorm_error(const Mesh& mesh, const Vector& uh, const GradientFunction& grad_u, int order = 6);

// Vector fields with `components` (<= 3) components; grad_u(x)(i, k) = d u_i / d x_k.
double l2_error_vector(const Mesh& mesh, const Vector& uh, const VectorFunction& u, int components, int order = 6);
double h1_seminorm_error_vector(const Mesh& mesh, const Vector& uh, const TensorFunction& grad_u, int components,
                                int order = 6);

}  // namespace fracfsi

#pragma once
// B-spline basis functions on a clamped uniform knot vector: degree + 1 knots at 0 and at
// 1, the inner knots evenly spaced. The basis of BSplineSurface (docs/geometry.md,
// "B-spline patch") and of its least-squares fit (python/surfctl/native/bspline_fit.py).
//
// The derivatives are the algorithm of L. Piegl and W. Tiller, "The NURBS Book", A2.3
// (DersBasisFuns), on fixed-size arrays so an evaluation allocates nothing.

#include <array>

namespace surfctl {

class ClampedUniformBasis {
 public:
  static constexpr int kMaxDegree = 5;
  static constexpr int kMaxDerivative = 2;

  /// count = number of control points along the direction (>= degree + 1), degree in
  /// [1, kMaxDegree]. Throws std::invalid_argument otherwise.
  ClampedUniformBasis(int count, int degree);

  int count() const { return count_; }
  int degree() const { return degree_; }
  int spans() const { return count_ - degree_; }  ///< the knot intervals of [0, 1]
  /// Knot i of the clamped uniform vector (0 <= i < count + degree + 1).
  double knot(int i) const;

  /// The basis functions that are non-zero at s ∈ [0, 1] and their first `derivatives`
  /// derivatives: values[k][j] = d^k N_{first + j}(s) / ds^k, j = 0..degree. Returns
  /// `first`, the index of the first non-zero function. s outside [0, 1] is clamped.
  using Values = std::array<std::array<double, kMaxDegree + 1>, kMaxDerivative + 1>;
  int evaluate(double s, int derivatives, Values& values) const;

 private:
  int count_, degree_;
};

}  // namespace surfctl

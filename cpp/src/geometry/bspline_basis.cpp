#include "surfctl/geometry/bspline_basis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace surfctl {

ClampedUniformBasis::ClampedUniformBasis(int count, int degree) : count_(count), degree_(degree) {
  if (degree < 1 || degree > kMaxDegree) {
    throw std::invalid_argument("ClampedUniformBasis: degree = " + std::to_string(degree) + ", expected 1.." +
                                std::to_string(kMaxDegree));
  }
  if (count < degree + 1) {
    throw std::invalid_argument("ClampedUniformBasis: count = " + std::to_string(count) +
                                ", expected at least degree + 1 = " + std::to_string(degree + 1));
  }
}

double ClampedUniformBasis::knot(int i) const {
  if (i <= degree_) return 0.0;
  if (i >= count_) return 1.0;
  return static_cast<double>(i - degree_) / static_cast<double>(spans());
}

int ClampedUniformBasis::evaluate(double s, int derivatives, Values& values) const {
  const int p = degree_;
  const int nd = std::clamp(derivatives, 0, kMaxDerivative);
  const double u = std::clamp(s, 0.0, 1.0);
  // The span [knot(k), knot(k + 1)) holding u; u = 1 belongs to the last span.
  const int span = p + std::min(static_cast<int>(std::floor(u * spans())), spans() - 1);

  // Piegl & Tiller A2.3: ndu holds the basis functions (upper triangle) and the knot
  // differences (lower triangle); a holds the derivative coefficients.
  std::array<std::array<double, kMaxDegree + 1>, kMaxDegree + 1> ndu{};
  std::array<double, kMaxDegree + 1> left{}, right{};
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knot(span + 1 - j);
    right[j] = knot(span + j) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) values[0][j] = ndu[j][p];
  std::array<std::array<double, kMaxDegree + 1>, 2> a{};
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= nd; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      values[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= nd; ++k) {
    for (int j = 0; j <= p; ++j) values[k][j] *= factor;
    factor *= (p - k);
  }
  return span - p;
}

}  // namespace surfctl

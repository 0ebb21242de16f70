#pragma once
// Gauss-Legendre quadrature for the analytic checks: nodes and weights on [-1, 1] by Newton
// iteration on the Legendre recurrence, exact for polynomials of degree 2n - 1.
#include <cmath>
#include <cstddef>
#include <vector>

namespace sph::verification {

struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) : x(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5));  // Chebyshev-like first guess
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;  // P_0, P_1
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        // p1 = P_n(z), p0 = P_{n-1}(z); P_n'(z) = n (z P_n - P_{n-1}) / (z^2 - 1).
        dp = n * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
  /// Composite rule on [a, b] with `panels` equal panels.
  template <class F>
  double integrate(F&& f, double a, double b, int panels) const {
    double sum = 0.0;
    const double hp = (b - a) / panels;
    for (int p = 0; p < panels; ++p) {
      const double mid = a + (p + 0.5) * hp;
      for (std::size_t i = 0; i < x.size(); ++i) sum += w[i] * 0.5 * hp * f(mid + 0.5 * hp * x[i]);
    }
    return sum;
  }
};

}  // namespace sph::verification

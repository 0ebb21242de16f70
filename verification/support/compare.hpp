#pragma once
// Small comparison helpers for verification tests. Each returns ::testing::AssertionResult so
// that a failure prints the values and the tolerance:
//   EXPECT_TRUE(relative_close(tau, G * std::sin(1.0), tol::kSpecConstitutive));
//
// Rules common to all of them:
//   * NaN never passes (neither as actual, expected nor tolerance).
//   * An infinite actual or expected value never passes (the difference is undefined).
//   * A negative tolerance never passes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace sph::verification {

namespace compare_detail {
inline std::string fmt(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
inline bool finite(double v) { return std::isfinite(v); }
}  // namespace compare_detail

/// |actual - expected| <= rel_tol * |expected|. For expected == 0 the relative error is
/// undefined; it then passes only if actual == 0 exactly (use within_abs for a tolerance about 0).
inline ::testing::AssertionResult relative_close(double actual, double expected, double rel_tol) {
  using compare_detail::fmt;
  if (!compare_detail::finite(actual) || !compare_detail::finite(expected) || !(rel_tol >= 0.0)) {
    return ::testing::AssertionFailure() << "relative_close: non-finite value or invalid tolerance: actual "
                                         << fmt(actual) << ", expected " << fmt(expected) << ", rel_tol "
                                         << fmt(rel_tol);
  }
  const double diff = std::fabs(actual - expected);
  const double bound = rel_tol * std::fabs(expected);
  if (diff <= bound && (expected != 0.0 || actual == 0.0)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "relative_close: actual " << fmt(actual) << ", expected " << fmt(expected)
                                       << ", relative error "
                                       << (expected != 0.0 ? fmt(diff / std::fabs(expected)) : std::string("inf"))
                                       << " > " << fmt(rel_tol);
}

/// |actual - expected| <= abs_tol.
inline ::testing::AssertionResult within_abs(double actual, double expected, double abs_tol) {
  using compare_detail::fmt;
  if (!compare_detail::finite(actual) || !compare_detail::finite(expected) || !(abs_tol >= 0.0)) {
    return ::testing::AssertionFailure() << "within_abs: non-finite value or invalid tolerance: actual "
                                         << fmt(actual) << ", expected " << fmt(expected) << ", abs_tol "
                                         << fmt(abs_tol);
  }
  const double diff = std::fabs(actual - expected);
  if (diff <= abs_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "within_abs: actual " << fmt(actual) << ", expected " << fmt(expected)
                                       << ", |difference| " << fmt(diff) << " > " << fmt(abs_tol);
}

/// Relative L2 difference ||a - b|| / ||b||.
///   * sizes differ, or any element is NaN or infinite: NaN (so every comparison with it fails);
///   * ||b|| = 0: 0 if ||a|| = 0 as well (identical, both zero), otherwise +infinity;
///   * empty vectors: 0 (two identical empty fields).
/// The norms are accumulated with scaling, so that huge or tiny magnitudes neither overflow
/// nor underflow.
inline double relative_l2(const std::vector<double>& a, const std::vector<double>& b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.size() != b.size()) return nan;
  // Scaled sums of squares: norm = scale * sqrt(ssq).
  double scale_d = 0.0, ssq_d = 1.0, scale_b = 0.0, ssq_b = 1.0;
  auto accumulate = [](double x, double& scale, double& ssq) {
    const double ax = std::fabs(x);
    if (ax == 0.0) return;
    if (ax > scale) {
      ssq = 1.0 + ssq * (scale / ax) * (scale / ax);
      scale = ax;
    } else {
      ssq += (ax / scale) * (ax / scale);
    }
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) return nan;
    accumulate(a[i] - b[i], scale_d, ssq_d);
    accumulate(b[i], scale_b, ssq_b);
  }
  if (scale_b == 0.0) return scale_d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (scale_d == 0.0) return 0.0;
  return (scale_d / scale_b) * std::sqrt(ssq_d / ssq_b);
}

/// relative_l2(actual, expected) <= rel_tol (fails for NaN, mismatched sizes, or a nonzero
/// actual against an all-zero expected).
inline ::testing::AssertionResult relative_l2_close(const std::vector<double>& actual,
                                                    const std::vector<double>& expected, double rel_tol) {
  using compare_detail::fmt;
  const double e = relative_l2(actual, expected);
  if (!std::isnan(e) && !std::isnan(rel_tol) && e <= rel_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "relative_l2_close: relative L2 difference " << fmt(e) << " > "
                                       << fmt(rel_tol) << " (sizes " << actual.size() << " and " << expected.size()
                                       << ")";
}

/// The same size and the same bits element for element (restarts, specialised kernels): stricter
/// than ==, it tells -0 from +0 and passes a NaN against the same NaN.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace sph::verification

// Names under which the engine and GPU tests (namespace sph::test) call these helpers.
namespace sph::test {
using sph::verification::relative_close;
using sph::verification::relative_l2;
using sph::verification::same_bits;
using sph::verification::within_abs;
/// Same as sph::verification::relative_l2_close.
inline ::testing::AssertionResult relative_l2_within(const std::vector<double>& actual,
                                                     const std::vector<double>& expected, double rel_tol) {
  return sph::verification::relative_l2_close(actual, expected, rel_tol);
}
}  // namespace sph::test

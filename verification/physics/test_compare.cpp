// Tests of the comparison helpers of verification/support/compare.hpp: they pass where they
// should, fail where they should, and NaN never passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "compare.hpp"
#include "tolerances.hpp"

namespace {

using sph::verification::relative_close;
using sph::verification::relative_l2;
using sph::verification::relative_l2_close;
using sph::verification::within_abs;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(Compare, RelativeClosePassesInsideTolerance) {
  EXPECT_TRUE(relative_close(1.0, 1.0, 0.0));
  EXPECT_TRUE(relative_close(1.004, 1.0, 5e-3));
  EXPECT_TRUE(relative_close(0.996, 1.0, 5e-3));
  EXPECT_TRUE(relative_close(-1.004e6, -1.0e6, 5e-3));  // sign of expected does not matter
  EXPECT_TRUE(relative_close(2.0e-300, 2.0e-300, 0.0));  // tiny magnitudes
}

TEST(Compare, RelativeCloseFailsOutsideTolerance) {
  EXPECT_FALSE(relative_close(1.006, 1.0, 5e-3));
  EXPECT_FALSE(relative_close(0.994, 1.0, 5e-3));
  EXPECT_FALSE(relative_close(1.0, -1.0, 5e-3));     // wrong sign
  EXPECT_FALSE(relative_close(1.0 + 1e-15, 1.0, 0.0));
  EXPECT_FALSE(relative_close(1.0, 1.0, -1.0));      // negative tolerance is invalid
}

TEST(Compare, RelativeCloseAgainstZeroNeedsExactZero) {
  EXPECT_TRUE(relative_close(0.0, 0.0, 1e-3));
  EXPECT_FALSE(relative_close(1e-300, 0.0, 1e-3));
  EXPECT_FALSE(relative_close(1e-300, 0.0, 1e300));
}

TEST(Compare, RelativeCloseNaNAndInfinityNeverPass) {
  EXPECT_FALSE(relative_close(kNaN, 1.0, 1.0));
  EXPECT_FALSE(relative_close(1.0, kNaN, 1.0));
  EXPECT_FALSE(relative_close(kNaN, kNaN, 1.0));
  EXPECT_FALSE(relative_close(1.0, 1.0, kNaN));
  EXPECT_FALSE(relative_close(kInf, kInf, 1.0));
  EXPECT_FALSE(relative_close(kInf, 1.0, 1e300));
  EXPECT_FALSE(relative_close(1.0, -kInf, 1.0));
}

TEST(Compare, RelativeCloseFailureMessageNamesTheValues) {
  const ::testing::AssertionResult r = relative_close(2.0, 1.0, 0.5);
  ASSERT_FALSE(r);
  const std::string msg = r.message();
  EXPECT_NE(msg.find("actual 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 1"), std::string::npos) << msg;
}

TEST(Compare, WithinAbsPassesAndFails) {
  EXPECT_TRUE(within_abs(1.0, 1.0, 0.0));
  EXPECT_TRUE(within_abs(1.05, 1.0, 0.0625));
  EXPECT_TRUE(within_abs(0.95, 1.0, 0.0625));
  EXPECT_TRUE(within_abs(1e-20, 0.0, 1e-19));  // the useful case: close to zero
  EXPECT_FALSE(within_abs(1.07, 1.0, 0.0625));
  EXPECT_FALSE(within_abs(-1e-18, 0.0, 1e-19));
  EXPECT_FALSE(within_abs(1.0, 1.0, -0.5));    // negative tolerance is invalid
}

TEST(Compare, WithinAbsNaNAndInfinityNeverPass) {
  EXPECT_FALSE(within_abs(kNaN, 0.0, 1e300));
  EXPECT_FALSE(within_abs(0.0, kNaN, 1e300));
  EXPECT_FALSE(within_abs(0.0, 0.0, kNaN));
  EXPECT_FALSE(within_abs(kInf, kInf, 1.0));
  EXPECT_FALSE(within_abs(kInf, 0.0, kInf));
}

TEST(Compare, RelativeL2Values) {
  // ||(3,4) - (0,0)|| etc.: a - b = (0.3, 0.4), ||b|| = 5 -> 0.5 / 5 = 0.1 exactly in decimal.
  const std::vector<double> b{3.0, 4.0};
  const std::vector<double> a{3.3, 4.4};
  EXPECT_NEAR(relative_l2(a, b), 0.1, 4 * sph::verification::tol::kDoubleEps);
  EXPECT_EQ(relative_l2(b, b), 0.0);
  EXPECT_EQ(relative_l2({}, {}), 0.0);
  // Scaling does not overflow or underflow.
  EXPECT_NEAR(relative_l2({3.3e200, 4.4e200}, {3e200, 4e200}), 0.1, 4 * sph::verification::tol::kDoubleEps);
  EXPECT_NEAR(relative_l2({3.3e-200, 4.4e-200}, {3e-200, 4e-200}), 0.1, 4 * sph::verification::tol::kDoubleEps);
}

TEST(Compare, RelativeL2ZeroReference) {
  EXPECT_EQ(relative_l2({0.0, 0.0}, {0.0, 0.0}), 0.0);
  EXPECT_EQ(relative_l2({0.0, 1e-300}, {0.0, 0.0}), kInf);
  EXPECT_TRUE(relative_l2_close({0.0, 0.0}, {0.0, 0.0}, 0.0));
  EXPECT_FALSE(relative_l2_close({0.0, 1e-300}, {0.0, 0.0}, 1e300));
}

TEST(Compare, RelativeL2InvalidInputIsNaN) {
  EXPECT_TRUE(std::isnan(relative_l2({1.0}, {1.0, 2.0})));
  EXPECT_TRUE(std::isnan(relative_l2({kNaN, 1.0}, {1.0, 1.0})));
  EXPECT_TRUE(std::isnan(relative_l2({1.0, 1.0}, {1.0, kNaN})));
  EXPECT_TRUE(std::isnan(relative_l2({kInf, 1.0}, {1.0, 1.0})));
}

TEST(Compare, RelativeL2ClosePassesAndFails) {
  const std::vector<double> b{3.0, 4.0};
  EXPECT_TRUE(relative_l2_close({3.3, 4.4}, b, 0.1 + 1e-12));
  EXPECT_FALSE(relative_l2_close({3.3, 4.4}, b, 0.1 - 1e-12));
  EXPECT_FALSE(relative_l2_close({3.0}, b, 1e300));
  EXPECT_FALSE(relative_l2_close({kNaN, 4.0}, b, 1e300));
  EXPECT_FALSE(relative_l2_close(b, b, kNaN));
}

TEST(Compare, EngineTestNamesAreTheSameHelpers) {
  EXPECT_TRUE(sph::test::relative_close(1.004, 1.0, 5e-3));
  EXPECT_FALSE(sph::test::relative_close(kNaN, 1.0, 5e-3));
  EXPECT_TRUE(sph::test::relative_l2_within({3.3, 4.4}, {3.0, 4.0}, 0.1 + 1e-12));
  EXPECT_FALSE(sph::test::relative_l2_within({3.3, 4.4}, {3.0, 4.0}, 0.1 - 1e-12));
  EXPECT_FALSE(sph::test::relative_l2_within({kNaN, 4.4}, {3.0, 4.0}, 1e300));
  EXPECT_EQ(sph::test::kGeostatic, sph::verification::tol::kGeostatic);
  EXPECT_EQ(sph::test::kPWaveSpeed, sph::verification::tol::kPWaveSpeed);
}

TEST(Compare, PrintedDigits) {
  namespace tol = sph::verification::tol;
  EXPECT_EQ(tol::printed_digits(0), 0.5);
  EXPECT_NEAR(tol::printed_digits(2), 0.005, 1e-18);
  EXPECT_NEAR(tol::printed_digits(6), 5e-7, 1e-21);
  // 3.80 printed: 3.804 passes, 3.806 does not.
  EXPECT_TRUE(within_abs(3.804, 3.80, tol::printed_digits(2)));
  EXPECT_FALSE(within_abs(3.806, 3.80, tol::printed_digits(2)));
}

}  // namespace

TEST(SameBits, EqualBitsOnlyNotEqualValues) {
  using sph::verification::same_bits;
  EXPECT_TRUE(same_bits(std::vector<double>{1.0, -2.5}, std::vector<double>{1.0, -2.5}));
  EXPECT_TRUE(same_bits(std::vector<double>{}, std::vector<double>{}));
  EXPECT_FALSE(same_bits(std::vector<double>{0.0}, std::vector<double>{-0.0})) << "== would pass";
  EXPECT_FALSE(same_bits(std::vector<double>{1.0}, std::vector<double>{1.0, 1.0})) << "sizes";
  EXPECT_FALSE(same_bits(std::vector<double>{1.0}, std::vector<double>{std::nextafter(1.0, 2.0)}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(same_bits(std::vector<double>{nan}, std::vector<double>{nan})) << "== would fail";
}

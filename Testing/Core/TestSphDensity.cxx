// The SPH measure (SphDensity.h): the kernel's normalisation and shape, the
// neighbour bins against brute force (outliers included), and the densities
// of a simple cubic lattice against the analytic lattice sum.
#include "sph/SphDensity.h"
#include "support/Errors.h"
#include "support/RandomStream.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace leaven;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Vec3> randomPoints(std::size_t n, std::uint64_t seed, double side) {
  RandomStream rng(seed, 0);
  std::vector<Vec3> p(n);
  for (Vec3& x : p)
    x = side * Vec3(rng.uniform(), rng.uniform(), rng.uniform());
  return p;
}

std::int64_t bruteNearest(const std::vector<Vec3>& x, const Vec3& q, std::int64_t self) {
  std::int64_t best = -1;
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < x.size(); ++j)
    if (static_cast<std::int64_t>(j) != self && (x[j] - q).squaredNorm() < best2) {
      best2 = (x[j] - q).squaredNorm();
      best = static_cast<std::int64_t>(j);
    }
  return best;
}

} // namespace

TEST(SphDensity, CubicSplineIntegratesToOneWithSupportTwoH) {
  const double h = 0.3;
  const CubicSplineKernel w(h);
  EXPECT_DOUBLE_EQ(w.support(), 0.6);
  EXPECT_DOUBLE_EQ(w.value(0.0), 1.0 / (kPi * h * h * h));
  EXPECT_DOUBLE_EQ(w.value(h), 0.25 / (kPi * h * h * h));
  EXPECT_EQ(w.value(2.0 * h), 0.0);
  EXPECT_EQ(w.value(3.0 * h), 0.0);
  // 4 pi int_0^2h W(x) x^2 dx by Simpson's rule on 20000 intervals.
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = 2.0 * h * i / n;
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * w.value(x) * x * x;
  }
  EXPECT_NEAR(4.0 * kPi * sum * (2.0 * h / n) / 3.0, 1.0, 1e-10);
  // The derivative against central differences.
  for (double x : {0.1 * h, 0.7 * h, 1.3 * h, 1.9 * h})
    EXPECT_NEAR(w.derivative(x), (w.value(x + 1e-7) - w.value(x - 1e-7)) / 2e-7, 1e-6 * w.value(0.0) / h);
  EXPECT_THROW(CubicSplineKernel(0.0), InvalidInput);
}

TEST(SphDensity, NearestMatchesBruteForceWithOutliers) {
  std::vector<Vec3> x = randomPoints(2000, 3, 1.0);
  x.push_back(Vec3(1e4, -3e3, 7.0)); // far outliers: the bins must grow, not the memory
  x.push_back(Vec3(-2e4, 5e3, 1e3));
  const NeighbourBins bins(x, 0.05);
  EXPECT_GT(bins.cell(), 0.05);
  for (std::size_t i = 0; i < x.size(); ++i)
    ASSERT_EQ(bins.nearest(x[i], static_cast<std::int64_t>(i)), bruteNearest(x, x[i], static_cast<std::int64_t>(i)))
        << i;
  // Queries anywhere, including outside the points' box.
  for (const Vec3& q : randomPoints(500, 4, 3.0))
    ASSERT_EQ(bins.nearest(q - Vec3::Constant(1.0)), bruteNearest(x, q - Vec3::Constant(1.0), -1));
  EXPECT_EQ(NeighbourBins(std::vector<Vec3>{}, 1.0).nearest(Vec3::Zero()), -1);
  const std::vector<Vec3> one{Vec3(1, 2, 3)};
  EXPECT_EQ(NeighbourBins(one, 1.0).nearest(one[0], 0), -1);
}

TEST(SphDensity, DensitiesMatchBruteForce) {
  const std::vector<Vec3> x = randomPoints(1500, 7, 1.0);
  const SphMeasure measure{0.07, 1000.0};
  const CubicSplineKernel w = measure.kernel();
  const std::vector<double> rho = sphDensities(x, NeighbourBins(x, w.support()), measure);
  for (std::size_t i = 0; i < x.size(); i += 7) {
    double sum = 0.0;
    for (const Vec3& y : x)
      sum += w.value((x[i] - y).norm());
    ASSERT_NEAR(rho[i], 1000.0 * std::pow(0.07, 3) * sum, 1e-12 * rho[i]);
  }
  EXPECT_THROW(kernelSums(x, NeighbourBins(x, 0.5 * w.support()), w), InvalidInput);
}

TEST(SphDensity, SimpleCubicLatticeHasTheAnalyticDensity) {
  // Spacing s, h = s: the neighbours within the support 2s are the 26 of the
  // 3x3x3 stencil (the 6 at 2s have W = 0), so rho / rho_0 = s^3 (W(0) + 6 W(s)
  // + 12 W(sqrt2 s) + 8 W(sqrt3 s)) = (1 + 6/4 + 12 (2 - sqrt2)^3 / 4 + 8 (2 - sqrt3)^3 / 4) / pi.
  const double s = 0.1;
  std::vector<Vec3> x;
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i)
        x.push_back(s * Vec3(i, j, k));
  const double expected =
      (1.0 + 1.5 + 3.0 * std::pow(2.0 - std::sqrt(2.0), 3) + 2.0 * std::pow(2.0 - std::sqrt(3.0), 3)) / kPi;
  const std::vector<double> rho = sphDensities(x, NeighbourBins(x, 2 * s), SphMeasure{s, 0.0});
  std::vector<char> interior(x.size());
  for (std::size_t n = 0; n < x.size(); ++n) {
    const Vec3 c = x[n] / s;
    interior[n] = c.minCoeff() >= 2 && c.maxCoeff() <= 9;
    if (interior[n]) {
      ASSERT_NEAR(rho[n], expected, 1e-12);
    }
  }
  const DensityStatistics st = densityStatistics(rho, interior);
  EXPECT_EQ(st.interior, 8u * 8u * 8u);
  EXPECT_NEAR(st.mean, expected, 1e-12);
  EXPECT_NEAR(st.relativeSpread, 0.0, 1e-6);
  // With a rest density, the same times rho_0.
  const std::vector<double> rho0 = sphDensities(x, NeighbourBins(x, 2 * s), SphMeasure{s, 998.0});
  EXPECT_NEAR(rho0[500], 998.0 * rho[500], 1e-9);
}

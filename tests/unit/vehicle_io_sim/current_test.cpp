#include "services/vehicle_io/core/sim/current.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace cohelm::vehicle_io::sim;

TEST(WaterCurrent, ConstantWhenSigmaIsZero) {
  WaterCurrent c({0.1, -0.05, 0.0, 30.0, 7});
  for (int i = 0; i < 1000; ++i) c.step(0.002);
  EXPECT_EQ(c.velocity().x, 0.1);
  EXPECT_EQ(c.velocity().y, -0.05);
}

TEST(WaterCurrent, GaussMarkovStatistics) {
  // Stationary std sigma and autocorrelation exp(-lag / T). 200000 samples at 0.05 s span
  // 10000 s = 2000 correlation times, so the sample std is good to a few per cent.
  const CurrentParams p{0.1, 0.0, 0.05, 5.0, 42};
  WaterCurrent c(p);
  const double dt = 0.05;
  const int n = 200000;
  const int lag = 100;  // 5 s = one correlation time
  std::vector<double> xs(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    c.step(dt);
    xs[i] = c.velocity().x;
    sum += xs[i];
  }
  const double mean = sum / n;
  double var = 0.0;
  double cov = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    var += (xs[i] - mean) * (xs[i] - mean);
    if (i + lag < xs.size()) cov += (xs[i] - mean) * (xs[i + lag] - mean);
  }
  var /= n;
  cov /= (n - lag);
  EXPECT_NEAR(mean, 0.1, 0.005);
  EXPECT_NEAR(std::sqrt(var), 0.05, 0.005);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.08);
}

TEST(WaterCurrent, SameSeedSameSequenceOtherSeedDiffers) {
  const CurrentParams p{0.0, 0.0, 0.05, 10.0, 3};
  WaterCurrent a(p);
  WaterCurrent b(p);
  CurrentParams q = p;
  q.seed = 4;
  WaterCurrent c(q);
  bool differs = false;
  for (int i = 0; i < 500; ++i) {
    a.step(0.002);
    b.step(0.002);
    c.step(0.002);
    ASSERT_EQ(a.velocity().x, b.velocity().x);
    ASSERT_EQ(a.velocity().y, b.velocity().y);
    differs = differs || a.velocity().x != c.velocity().x;
  }
  EXPECT_TRUE(differs);
}

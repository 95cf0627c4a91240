// The sweep's statistics: Wilson intervals against published values, percentiles, the risk ratio.
#include <deconflict/eval/statistics.hpp>

#include <deconflict/types.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace deconflict::eval {
namespace {

TEST(WilsonInterval, MatchesNewcombesPublishedValues) {
  // Newcombe (1998), Statistics in Medicine 17:857, table II, method 3 (score interval without correction).
  struct Case {
    std::uint64_t k, n;
    double lo, hi;
  };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const Interval w = wilsonInterval(c.k, c.n);
    EXPECT_NEAR(w.lo, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, 5e-5) << c.k << "/" << c.n;
  }
  EXPECT_EQ(wilsonInterval(0, 0).lo, 0.0);
  EXPECT_EQ(wilsonInterval(0, 0).hi, 1.0);
  EXPECT_EQ(wilsonInterval(10, 10).hi, 1.0);
  EXPECT_NEAR(wilsonInterval(10, 10).lo, 0.7225, 5e-5);
}

TEST(Percentile, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> v{1.0, 2.0, 4.0, 8.0, 16.0};
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 1.0), 16.0);
  EXPECT_EQ(percentile(v, 0.5), 4.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.1), 1.4);   // 0.4 of the way from 1 to 2 (Hyndman and Fan type 7)
  EXPECT_DOUBLE_EQ(percentile(v, 0.95), 14.4);
  EXPECT_EQ(percentile({3.0}, 0.3), 3.0);
  EXPECT_EQ(mean(v), 6.2);
  EXPECT_EQ(mean({}), 0.0);
}

TEST(RiskRatio, IsTheRatioOfRatesWithTheKatzInterval) {
  const RiskRatio r = riskRatio(10, 100, 50, 100);
  EXPECT_DOUBLE_EQ(r.value, 0.2);
  ASSERT_TRUE(r.katz.has_value());
  // log(0.2) +- z sqrt(1/10 - 1/100 + 1/50 - 1/100)
  const double se = std::sqrt(0.1 - 0.01 + 0.02 - 0.01);
  EXPECT_NEAR(r.katz->lo, 0.2 * std::exp(-kZ95 * se), 1e-15);
  EXPECT_NEAR(r.katz->hi, 0.2 * std::exp(kZ95 * se), 1e-15);
  EXPECT_FALSE(riskRatio(0, 100, 50, 100).katz.has_value());
  EXPECT_EQ(riskRatio(0, 100, 50, 100).value, 0.0);
  EXPECT_THROW((void)riskRatio(1, 100, 0, 100), PreconditionError);
}

}  // namespace
}  // namespace deconflict::eval

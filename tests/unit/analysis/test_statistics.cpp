// Confidence intervals (analysis/statistics.hpp): the Student t quantile against reference
// values (the inverse t distribution to 9 digits, e.g. scipy.stats.t.ppf(0.975, dof)); the t
// interval's coverage on normal samples; batch means of a record against the means computed by
// hand; the record interval shrinking as 1 / sqrt(blocks) for white noise.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/analysis/statistics.hpp>
#include <icedem/core/random.hpp>

using namespace icedem;

TEST_CASE("student_t975: the table and the expansion against the inverse t distribution",
          "[unit][analysis][statistics]") {
  struct Ref {
    std::size_t dof;
    double t;
  };
  // t_{0.975, dof} to 9 digits; the table holds 4 decimals (5e-5), the Cornish-Fisher expansion
  // to 1/dof^3 is within 1e-4 from dof = 31 on (its first neglected term ~ 1/dof^4)
  for (const Ref r :
       {Ref{1, 12.7062047}, Ref{2, 4.30265273}, Ref{5, 2.57058184}, Ref{10, 2.22813885},
        Ref{30, 2.04227246}, Ref{31, 2.03951345}, Ref{40, 2.02107539}, Ref{60, 2.00029782},
        Ref{100, 1.98397152}, Ref{1000, 1.96233908}}) {
    INFO("dof = " << r.dof);
    CHECK(std::abs(load::student_t975(r.dof) - r.t) < 1e-4);
  }
  CHECK_THROWS_WITH(load::student_t975(0), Catch::Contains("degrees of freedom"));
}

TEST_CASE("mean_ci95 covers the true mean of normal samples 95 % of the time",
          "[unit][analysis][statistics]") {
  // 4000 samples of n = 5 (the smallest ensemble issue 15 asks for) from N(3, 2^2): the interval
  // holds the mean in 95 % of them; the binomial standard error of the count is 0.34 %, so
  // +-1.5 % is 4.4 standard errors
  Rng rng(11);
  int hit = 0;
  const int trials = 4000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x;
    for (int i = 0; i < 5; ++i) x.push_back(3 + 2 * rng.normal());
    const auto c = load::mean_ci95(x);
    REQUIRE(c.has_interval());
    hit += std::abs(c.mean - 3) <= c.half_width;
  }
  CHECK(static_cast<double>(hit) / trials == Approx(0.95).margin(0.015));
  // one value: a mean, no interval; none: nothing
  CHECK(!load::mean_ci95({4.0}).has_interval());
  CHECK(load::mean_ci95({4.0}).mean == 4.0);
  CHECK(load::mean_ci95({}).n == 0);
  // two values a, b: mean (a + b) / 2, half-width t_1 |a - b| / 2 (s = |a - b| / sqrt 2)
  const auto two = load::mean_ci95({1.0, 3.0});
  CHECK(two.mean == 2.0);
  CHECK(two.half_width == Approx(12.7062 * 1.0).epsilon(1e-12));
}

TEST_CASE("batch_means: equal time blocks from t0, their means", "[unit][analysis][statistics]") {
  // samples every 0.1 s from 0 to 1.0 (11 samples), y = t; from t0 = 0.2 in 2 blocks of 0.4 s:
  // [0.2, 0.6) holds 0.2..0.5, [0.6, 1.0] holds 0.6..1.0 (the last sample closes the last block)
  std::vector<double> t, y;
  for (int i = 0; i <= 10; ++i) t.push_back(0.1 * i), y.push_back(0.1 * i);
  const auto b = load::batch_means(t, y, 0.2 - 1e-12, 2);
  REQUIRE(b.size() == 2);
  CHECK(b[0] == Approx(0.35).epsilon(1e-12));
  CHECK(b[1] == Approx(0.8).epsilon(1e-12));
  CHECK(load::batch_means(t, y, 2.0, 3).empty());  // nothing after t0
  CHECK_THROWS_WITH(load::batch_means(t, {1.0}, 0.0, 2), Catch::Contains("differ in length"));
  // white noise of standard deviation 1 sampled 10 000 times, 0.5 s blocks: 19 blocks of ~526
  // samples, block means of deviation 1 / sqrt(526), a half-width t_18 / sqrt(526 x 19) =
  // 2.1009 / 100
  Rng rng(5);
  std::vector<double> tt, yy;
  for (int i = 0; i < 10000; ++i) tt.push_back(1e-3 * i), yy.push_back(rng.normal());
  const auto c = load::record_mean_ci95(tt, yy, 0.0, 0.5);
  CHECK(c.n == 19);  // floor(9.999 / 0.5)
  // the sample deviation of 19 block means is itself uncertain by 1 / sqrt(2 x 18) = 17 %: 35 %
  CHECK(c.half_width == Approx(2.1009 / 100).epsilon(0.35));
  CHECK(std::abs(c.mean) < 3 * c.half_width);
}

// Sampling designs (saltus/jump/sampling.hpp): Sobol's sequence against its published first
// points and its defining recurrence, the balance of every 2^k first points, the digital shift,
// and the Latin hypercube's one point per interval; the sweeps that run them.
#include "saltus/jump/sampling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <vector>

namespace {

using Points = std::vector<std::vector<double>>;

/// Whether the k-th coordinate of points[0..n) puts one point in each of the n intervals
/// [j, j + 1) / n.
bool one_per_interval(const Points& points, std::size_t n, std::size_t k) {
  std::vector<int> hits(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = points[i][k];
    if (!(x >= 0.0 && x < 1.0)) return false;
    ++hits[static_cast<std::size_t>(x * static_cast<double>(n))];
  }
  return std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; });
}

// The first eight points of the two-dimensional sequence, as Joe and Kuo's generator and
// SciPy's qmc.Sobol(d=2, scramble=False) give them.
TEST(Sobol, FirstPointsAreThePublishedOnes) {
  const Points expected = {{0, 0},         {0.5, 0.5},     {0.75, 0.25},   {0.25, 0.75},
                           {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  EXPECT_EQ(saltus::sobol_points(8, 2), expected);
}

// Point i is the XOR of the direction numbers V_k of the set bits k - 1 of i's Gray code
// i ^ (i >> 1): the same points by another route than the generator's one-bit updates. V_k is
// the point whose Gray code is 2^(k-1) alone; each is m_k 2^(32 - k) with m_k odd, below 2^k.
TEST(Sobol, GeneratorFollowsTheGrayCode) {
  const int dims = saltus::kMaxSobolDimensions;
  const std::size_t n = 1024;
  const Points p = saltus::sobol_points(n, dims);
  auto gray_inverse = [](std::size_t g) {
    std::size_t i = 0;
    for (; g; g >>= 1) i ^= g;
    return i;
  };
  std::vector<std::vector<std::uint32_t>> v(11, std::vector<std::uint32_t>(dims));
  for (int k = 1; k <= 10; ++k)
    for (int d = 0; d < dims; ++d)
      v[k][d] =
          static_cast<std::uint32_t>(std::ldexp(p[gray_inverse(std::size_t{1} << (k - 1))][d], 32));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t g = i ^ (i >> 1);
    for (int d = 0; d < dims; ++d) {
      std::uint32_t x = 0;
      for (int k = 1; k <= 10; ++k)
        if ((g >> (k - 1)) & 1u) x ^= v[k][d];
      ASSERT_EQ(std::ldexp(static_cast<double>(x), -32), p[i][d]) << "point " << i << ", " << d;
    }
  }
  for (int k = 1; k <= 10; ++k)
    for (int d = 0; d < dims; ++d) {
      const std::uint32_t m = v[k][d] >> (32 - k);
      EXPECT_EQ(m << (32 - k), v[k][d]) << k << ", " << d;
      EXPECT_EQ(m % 2, 1u) << k << ", " << d;
    }
}

// Every first 2^k points put one point in each interval of length 2^-k of every coordinate, and
// the first two coordinates form a (0, 2)-sequence: one point in each of the 2^k boxes of
// 2^-a by 2^-(k-a).
TEST(Sobol, EveryFirstPowerOfTwoPointsIsBalanced) {
  const Points p = saltus::sobol_points(4096, saltus::kMaxSobolDimensions);
  for (std::size_t n = 1; n <= 4096; n *= 2)
    for (int d = 0; d < saltus::kMaxSobolDimensions; ++d)
      EXPECT_TRUE(one_per_interval(p, n, static_cast<std::size_t>(d))) << n << " points, " << d;
  for (int k = 1; k <= 10; ++k) {
    const std::size_t n = std::size_t{1} << k;
    for (int a = 0; a <= k; ++a) {
      std::set<std::pair<int, int>> boxes;
      for (std::size_t i = 0; i < n; ++i)
        boxes.insert({static_cast<int>(std::ldexp(p[i][0], a)),
                      static_cast<int>(std::ldexp(p[i][1], k - a))});
      EXPECT_EQ(boxes.size(), n) << "2^" << k << " points, boxes 2^-" << a;
    }
  }
}

// The digital shift keeps the balance, is the seed's alone, and moves every coordinate.
TEST(Sobol, ShiftedSequenceKeepsItsBalance) {
  const Points a = saltus::sobol_points(256, 5, 7), b = saltus::sobol_points(256, 5, 7);
  const Points c = saltus::sobol_points(256, 5, 8), plain = saltus::sobol_points(256, 5);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (std::size_t n = 1; n <= 256; n *= 2)
    for (std::size_t d = 0; d < 5; ++d) EXPECT_TRUE(one_per_interval(a, n, d)) << n << ", " << d;
  for (std::size_t d = 0; d < 5; ++d) EXPECT_NE(a[0][d], plain[0][d]) << d;
}

TEST(Sobol, RefusesDimensionsItHasNoDirectionNumbersFor) {
  EXPECT_THROW(saltus::sobol_points(4, 0), std::invalid_argument);
  EXPECT_THROW(saltus::sobol_points(4, saltus::kMaxSobolDimensions + 1), std::invalid_argument);
  EXPECT_TRUE(saltus::sobol_points(0, 3).empty());
}

// One point in each of the n intervals of every coordinate, for any n; a seed gives the same
// points again, another seed others.
TEST(LatinHypercube, OnePointInEachIntervalOfEveryCoordinate) {
  for (const std::size_t n : {1u, 2u, 3u, 10u, 97u, 1000u}) {
    const Points p = saltus::latin_hypercube_points(n, 4, 11);
    ASSERT_EQ(p.size(), n);
    for (std::size_t d = 0; d < 4; ++d) EXPECT_TRUE(one_per_interval(p, n, d)) << n << ", " << d;
  }
  EXPECT_EQ(saltus::latin_hypercube_points(50, 3, 5), saltus::latin_hypercube_points(50, 3, 5));
  EXPECT_NE(saltus::latin_hypercube_points(50, 3, 5), saltus::latin_hypercube_points(50, 3, 6));
  EXPECT_THROW(saltus::latin_hypercube_points(5, 0, 1), std::invalid_argument);
}

// The pairing of intervals is random: over many seeds each interval of the second coordinate
// meets the first coordinate's lowest interval about equally often.
TEST(LatinHypercube, IntervalsArePairedUniformly) {
  const std::size_t n = 8, seeds = 4000;
  std::vector<int> meets(n, 0);
  for (std::uint64_t s = 0; s < seeds; ++s) {
    const Points p = saltus::latin_hypercube_points(n, 2, s);
    for (const auto& x : p)
      if (x[0] < 1.0 / n) ++meets[static_cast<std::size_t>(x[1] * n)];
  }
  // 500 expected in each; a binomial's standard deviation is about 21.
  for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(meets[j], 500, 100) << j;
}

TEST(Sampling, ParsesDesignsAndRefusesOthers) {
  const saltus::Sampling s = saltus::parse_sampling("sobol:16");
  EXPECT_EQ(s.design, saltus::SamplingDesign::sobol);
  EXPECT_EQ(s.count, 16u);
  EXPECT_FALSE(s.seed);
  EXPECT_EQ(saltus::parse_sampling("lhs:1").design, saltus::SamplingDesign::latin_hypercube);
  for (const char* bad : {"", "sobol", "sobol:", "sobol:0", "sobol:-2", "sobol:1.5", "lhs:x",
                          "grid:4", "lhs:2000000", "lhs:4:5", " lhs:4"})
    EXPECT_THROW(saltus::parse_sampling(bad), std::invalid_argument) << "'" << bad << "'";
}

}  // namespace

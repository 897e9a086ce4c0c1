// Sampling designs (see saltus/jump/sampling.hpp).
#include "saltus/jump/sampling.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace saltus {
namespace {

/// One row of Joe and Kuo's table for a coordinate past the first: the degree s of its
/// primitive polynomial, the polynomial's inner coefficients a (bits), and the initial direction
/// numbers m_1..m_s (odd, m_k < 2^k).
struct JoeKuoRow {
  int s;
  std::uint32_t a;
  std::array<std::uint32_t, 7> m;
};

/// Coordinates 2 to 32 of `new-joe-kuo-6.21201` (S. Joe and F. Y. Kuo, "Constructing Sobol
/// sequences with better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635).
constexpr JoeKuoRow kJoeKuo[kMaxSobolDimensions - 1] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},
};

constexpr int kBits = 32;
constexpr double kTwoToMinus32 = 1.0 / 4294967296.0;

/// V_1..V_32 of coordinate `dim` (0-based), V_k = m_k 2^(32 - k), as 32-bit integers: the first
/// coordinate's m_k are all 1; the others' follow Sobol's recurrence from their row's m_1..m_s,
///   V_k = V_(k-s) ^ (V_(k-s) >> s) ^ sum_(j=1)^(s-1) a_j V_(k-j)   (k > s).
std::array<std::uint32_t, kBits + 1> direction_numbers(int dim) {
  std::array<std::uint32_t, kBits + 1> v{};  // v[k] for k = 1..32
  if (dim == 0) {
    for (int k = 1; k <= kBits; ++k) v[k] = std::uint32_t{1} << (kBits - k);
    return v;
  }
  const JoeKuoRow& row = kJoeKuo[dim - 1];
  const int s = row.s;
  for (int k = 1; k <= s; ++k) v[k] = row.m[static_cast<std::size_t>(k - 1)] << (kBits - k);
  for (int k = s + 1; k <= kBits; ++k) {
    v[k] = v[k - s] ^ (v[k - s] >> s);
    for (int j = 1; j < s; ++j)
      if ((row.a >> (s - 1 - j)) & 1u) v[k] ^= v[k - j];
  }
  return v;
}

/// A uniform index in [0, bound) from the generator, by rejection (no modulo bias).
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t threshold = (0 - bound) % bound;  // 2^64 mod bound
  std::uint64_t r = rng();
  while (r < threshold) r = rng();
  return r % bound;
}

/// A uniform double in [0, 1) with 53 random bits.
double uniform_unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

std::vector<std::vector<double>> sobol_points(std::size_t n, int dims,
                                              std::optional<std::uint64_t> shift_seed) {
  if (dims < 1 || dims > kMaxSobolDimensions)
    throw std::invalid_argument("a Sobol sequence has 1 to " + std::to_string(kMaxSobolDimensions) +
                                " coordinates (asked for " + std::to_string(dims) + ")");
  if (n > (std::size_t{1} << kBits))
    throw std::invalid_argument(
        "a Sobol sequence of 32-bit direction numbers has at most 2^32 "
        "points");
  const auto d = static_cast<std::size_t>(dims);
  std::vector<std::array<std::uint32_t, kBits + 1>> v(d);
  for (std::size_t j = 0; j < d; ++j) v[j] = direction_numbers(static_cast<int>(j));
  std::vector<std::uint32_t> mask(d, 0);
  if (shift_seed) {
    std::mt19937_64 rng(*shift_seed);
    for (auto& m : mask) m = static_cast<std::uint32_t>(rng() >> 32);
  }
  // Gray-code order: point i differs from point i - 1 by the direction number of the lowest
  // zero bit of i - 1.
  std::vector<std::vector<double>> points(n, std::vector<double>(d));
  std::vector<std::uint32_t> x(d, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      int c = 1;
      for (std::size_t b = i - 1; b & 1u; b >>= 1) ++c;
      for (std::size_t j = 0; j < d; ++j) x[j] ^= v[j][static_cast<std::size_t>(c)];
    }
    for (std::size_t j = 0; j < d; ++j) points[i][j] = (x[j] ^ mask[j]) * kTwoToMinus32;
  }
  return points;
}

std::vector<std::vector<double>> latin_hypercube_points(std::size_t n, int dims,
                                                        std::uint64_t seed) {
  if (dims < 1)
    throw std::invalid_argument("a Latin hypercube needs at least one coordinate (asked for " +
                                std::to_string(dims) + ")");
  const auto d = static_cast<std::size_t>(dims);
  std::vector<std::vector<double>> points(n, std::vector<double>(d));
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> interval(n);
  const double count = static_cast<double>(n);
  for (std::size_t j = 0; j < d; ++j) {
    // The intervals of coordinate j in a random order (Fisher and Yates).
    std::iota(interval.begin(), interval.end(), std::size_t{0});
    for (std::size_t i = n; i > 1; --i) std::swap(interval[i - 1], interval[uniform_index(rng, i)]);
    for (std::size_t i = 0; i < n; ++i) {
      // A uniform place within the interval, kept inside it against rounding.
      const std::size_t k = interval[i];
      double x = (static_cast<double>(k) + uniform_unit(rng)) / count;
      while (static_cast<std::size_t>(x * count) > k) x = std::nextafter(x, 0.0);
      while (static_cast<std::size_t>(x * count) < k) x = std::nextafter(x, 1.0);
      points[i][j] = x;
    }
  }
  return points;
}

Sampling parse_sampling(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string usage = "bad --sample '" + spec + "': expected sobol:N or lhs:N";
  if (colon == std::string::npos) throw std::invalid_argument(usage);
  const std::string name = spec.substr(0, colon), count = spec.substr(colon + 1);
  Sampling s;
  if (name == "sobol")
    s.design = SamplingDesign::sobol;
  else if (name == "lhs")
    s.design = SamplingDesign::latin_hypercube;
  else
    throw std::invalid_argument(usage + " (a design '" + name + "' is not known)");
  std::size_t n = 0;
  const auto r = std::from_chars(count.data(), count.data() + count.size(), n);
  if (count.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size() || n < 1 ||
      n > 1000000)
    throw std::invalid_argument("bad --sample '" + spec + "': N '" + count +
                                "' must be an integer in [1, 1000000]");
  s.count = n;
  return s;
}

const char* to_string(SamplingDesign design) {
  return design == SamplingDesign::sobol ? "sobol" : "lhs";
}

std::vector<std::vector<double>> unit_points(const Sampling& sampling, int dims) {
  if (sampling.design == SamplingDesign::sobol)
    return sobol_points(sampling.count, dims, sampling.seed);
  return latin_hypercube_points(sampling.count, dims, sampling.seed.value_or(0));
}

}  // namespace saltus

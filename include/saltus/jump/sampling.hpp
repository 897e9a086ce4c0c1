#pragma once
/// Sampling designs: where in a box of parameter ranges the points of a study go. A grid is the
/// cartesian product of evenly spaced values (saltus/jump/sweep.hpp); these designs place a
/// given number of points in the unit cube [0, 1)^dims, which a sweep scales to its ranges.
///
/// - Sobol's sequence (Sobol 1967), with the direction numbers of Joe and Kuo (2008,
///   `new-joe-kuo-6.21201`), in Gray-code order (Antonov and Saleev 1979) as Joe and Kuo's own
///   generator and SciPy's `qmc.Sobol(scramble=False)` give it: point 0 is the origin, and every
///   first 2^k points put one point in each of the 2^k intervals [j, j + 1) / 2^k of every
///   coordinate. With a seed the sequence is digitally shifted (every coordinate's 32 bits XOR a
///   random mask of its own), which keeps that balance.
/// - A Latin hypercube (McKay, Beckman and Conover 1979): n points, one in each of the n
///   intervals [j, j + 1) / n of every coordinate, at a uniformly random place within it, the
///   intervals of each coordinate paired at random.
///
/// Random numbers come from std::mt19937_64 (its sequence is the C++ standard's) turned into
/// doubles and indices here, not by the standard library's distributions, so that one seed
/// gives the same points on every platform.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace saltus {

/// The most coordinates sobol_points() gives (rows of Joe and Kuo's table carried here).
inline constexpr int kMaxSobolDimensions = 32;

/// The first n points of Sobol's sequence in [0, 1)^dims, each a vector of dims coordinates.
/// With `shift_seed`, digitally shifted by masks drawn from it. Throws std::invalid_argument
/// for dims outside [1, kMaxSobolDimensions] or n above 2^32.
std::vector<std::vector<double>> sobol_points(std::size_t n, int dims,
                                              std::optional<std::uint64_t> shift_seed = {});

/// A Latin hypercube of n points in [0, 1)^dims from `seed`. Throws std::invalid_argument for
/// dims < 1.
std::vector<std::vector<double>> latin_hypercube_points(std::size_t n, int dims,
                                                        std::uint64_t seed);

/// How a study places its points.
enum class SamplingDesign { sobol, latin_hypercube };

/// A design, its number of points, and the seed of its random numbers (a Sobol sequence without
/// one is unshifted; a Latin hypercube without one is drawn from seed 0).
struct Sampling {
  SamplingDesign design = SamplingDesign::sobol;
  std::size_t count = 0;
  std::optional<std::uint64_t> seed;
};

/// Parses "sobol:N" or "lhs:N" (N an integer in [1, 1000000]). Throws std::invalid_argument
/// naming the problem.
Sampling parse_sampling(const std::string& spec);

/// "sobol" or "lhs", as parse_sampling() reads them.
const char* to_string(SamplingDesign design);

/// The points of `sampling` in [0, 1)^dims: sobol_points() or latin_hypercube_points().
std::vector<std::vector<double>> unit_points(const Sampling& sampling, int dims);

}  // namespace saltus

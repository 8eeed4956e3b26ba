#pragma once
// The size distributions a generated packing draws its radii from. Draws are mapped from
// std::mt19937_64 by this code, not by the standard library's distributions (whose output is
// implementation-defined), so a seed gives the same radii with any standard library; the
// lognormal draw also needs std::log, std::sqrt and std::cos, which glibc rounds the same way on
// every machine.
#include <cstddef>
#include <random>
#include <string>
#include <variant>
#include <vector>

namespace mcdem {

// Radii uniform in [smallest, largest].
struct UniformRadii {
  double smallest = 0.8e-3, largest = 1.2e-3; // [m]
};

// ln r normal with mean ln(median) and standard deviation sigma, truncated to
// median·exp(±clip·sigma): the tails of an untruncated lognormal would put a few grains many
// times the median in a large packing, which coarsens every cell grid built on it.
struct LognormalRadii {
  double median = 1e-3; // [m]
  double sigma = 0.2;   // of ln r
  double clip = 3.0;    // in units of sigma: 99.7 % of the untruncated draws are kept
};

// Two sizes: exactly round(small_fraction · count) grains of small_radius, the others
// size_ratio times larger.
struct BidisperseRadii {
  double small_radius = 0.7e-3; // [m]
  double size_ratio = 1.4;      // large over small radius, ≥ 1
  double small_fraction = 0.5;  // by number, in [0, 1]
};

using RadiusDistribution = std::variant<UniformRadii, LognormalRadii, BidisperseRadii>;

// An empty string when the parameters make sense, else what is wrong with them.
std::string radius_distribution_problem(const RadiusDistribution& distribution);

double smallest_possible_radius(const RadiusDistribution& distribution);
double largest_possible_radius(const RadiusDistribution& distribution);

// `count` radii, in an order unrelated to their sizes (bidisperse: the small ones first; the
// caller places grains at random, so order carries no meaning). Throws std::invalid_argument
// when radius_distribution_problem is not empty.
std::vector<double> draw_radii(const RadiusDistribution& distribution, std::size_t count,
                               std::mt19937_64& engine);

// Uniform in [0, 1) from the top 53 bits of one draw.
inline double unit_uniform(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

} // namespace mcdem

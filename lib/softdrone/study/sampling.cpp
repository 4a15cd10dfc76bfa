#include "softdrone/study/sampling.hpp"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <numeric>
#include <random>
#include <stdexcept>

namespace softdrone {

std::vector<std::vector<int>> full_grid(const std::vector<int>& level_counts) {
  std::size_t total = 1;
  for (int n : level_counts) {
    if (n < 1) throw std::invalid_argument("full_grid: every dimension needs at least one level");
    total *= static_cast<std::size_t>(n);
  }
  std::vector<std::vector<int>> rows(total, std::vector<int>(level_counts.size(), 0));
  for (std::size_t i = 0; i < total; ++i) {
    std::size_t rest = i;
    for (std::size_t j = level_counts.size(); j-- > 0;) {
      const auto n = static_cast<std::size_t>(level_counts[j]);
      rows[i][j] = static_cast<int>(rest % n);
      rest /= n;
    }
  }
  return rows;
}

std::vector<std::vector<double>> latin_hypercube(int count, int dims, std::uint64_t seed) {
  if (count < 1 || dims < 1) throw std::invalid_argument("latin_hypercube: count and dims >= 1");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count),
                                          std::vector<double>(static_cast<std::size_t>(dims)));
  std::vector<int> strata(static_cast<std::size_t>(count));
  for (int j = 0; j < dims; ++j) {
    std::iota(strata.begin(), strata.end(), 0);
    // Fisher-Yates with our own draws: std::shuffle's algorithm is implementation-defined,
    // and studies must give the same samples with every standard library.
    for (std::size_t i = strata.size(); i > 1; --i) {
      const auto k = static_cast<std::size_t>(rng() % i);
      std::swap(strata[i - 1], strata[k]);
    }
    for (int i = 0; i < count; ++i) {
      const double u = unit(rng);
      points[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          (strata[static_cast<std::size_t>(i)] + u) / count;
    }
  }
  return points;
}

std::vector<std::vector<double>> sobol_points(int count, int dims, std::uint64_t seed) {
  if (count < 1 || dims < 1) throw std::invalid_argument("sobol_points: count and dims >= 1");
  if (dims > kSobolMaxDimension) {
    throw std::invalid_argument("sobol_points: at most " + std::to_string(kSobolMaxDimension) +
                                " dimensions are supported");
  }
  std::vector<std::uint32_t> shift(static_cast<std::size_t>(dims), 0u);
  if (seed != 0) {
    std::mt19937_64 rng(seed);
    for (auto& s : shift) s = static_cast<std::uint32_t>(rng() >> 32);
  }
  // Boost's engine (Joe-Kuo new-joe-kuo-6.21201, Gray-code order) starts at the sequence's
  // second point: point 0 is the origin.
  boost::random::sobol_engine<std::uint32_t, 32> engine(static_cast<std::size_t>(dims));
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count),
                                          std::vector<double>(static_cast<std::size_t>(dims)));
  constexpr double kScale = 1.0 / 4294967296.0;  // 2^-32
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t d = 0; d < shift.size(); ++d) {
      const std::uint32_t x = i == 0 ? 0u : engine();
      points[i][d] = static_cast<double>(x ^ shift[d]) * kScale;
    }
  }
  return points;
}

}  // namespace softdrone

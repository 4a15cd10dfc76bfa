#include "study/sampling.hpp"

#include <algorithm>
#include <array>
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

namespace {
// Joe & Kuo (2008), new-joe-kuo-6.21201: for dimensions 2..10 the degree s of the primitive
// polynomial, its coefficients a (interior bits), and the initial direction integers m_1..m_s.
// Dimension 1 is the van der Corput sequence (all m_k = 1).
struct SobolRow {
  int s;
  unsigned a;
  std::array<unsigned, 5> m;
};
constexpr std::array<SobolRow, kSobolMaxDimension - 1> kJoeKuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
}};
constexpr int kBits = 32;

// Direction numbers v_k = m_k * 2^(32-k), k = 1..32, for dimension D (0-based).
std::array<std::uint32_t, kBits> direction_numbers(int d) {
  std::array<std::uint32_t, kBits> v{};
  if (d == 0) {
    for (int k = 0; k < kBits; ++k) v[static_cast<std::size_t>(k)] = 1u << (kBits - 1 - k);
    return v;
  }
  const SobolRow& row = kJoeKuo[static_cast<std::size_t>(d - 1)];
  const int s = row.s;
  std::array<std::uint64_t, kBits> m{};
  for (int k = 0; k < s; ++k) m[static_cast<std::size_t>(k)] = row.m[static_cast<std::size_t>(k)];
  // m_k = 2 a_1 m_{k-1} ^ 4 a_2 m_{k-2} ^ ... ^ 2^s m_{k-s} ^ m_{k-s} (Bratley & Fox recurrence).
  for (int k = s; k < kBits; ++k) {
    std::uint64_t value =
        m[static_cast<std::size_t>(k - s)] ^ (m[static_cast<std::size_t>(k - s)] << s);
    for (int i = 1; i < s; ++i) {
      const unsigned bit = (row.a >> (s - 1 - i)) & 1u;
      if (bit) value ^= m[static_cast<std::size_t>(k - i)] << i;
    }
    m[static_cast<std::size_t>(k)] = value;
  }
  for (int k = 0; k < kBits; ++k) {
    v[static_cast<std::size_t>(k)] =
        static_cast<std::uint32_t>(m[static_cast<std::size_t>(k)] << (kBits - 1 - k));
  }
  return v;
}
}  // namespace

std::vector<std::vector<double>> sobol_points(int count, int dims, std::uint64_t seed) {
  if (count < 1 || dims < 1) throw std::invalid_argument("sobol_points: count and dims >= 1");
  if (dims > kSobolMaxDimension) {
    throw std::invalid_argument("sobol_points: at most " + std::to_string(kSobolMaxDimension) +
                                " dimensions are supported");
  }
  std::vector<std::array<std::uint32_t, kBits>> v;
  for (int d = 0; d < dims; ++d) v.push_back(direction_numbers(d));
  std::vector<std::uint32_t> shift(static_cast<std::size_t>(dims), 0u);
  if (seed != 0) {
    std::mt19937_64 rng(seed);
    for (auto& s : shift) s = static_cast<std::uint32_t>(rng() >> 32);
  }
  std::vector<std::uint32_t> x(static_cast<std::size_t>(dims), 0u);
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count),
                                          std::vector<double>(static_cast<std::size_t>(dims)));
  constexpr double kScale = 1.0 / 4294967296.0;  // 2^-32
  for (int i = 0; i < count; ++i) {
    if (i > 0) {
      // Gray-code order: point i differs from point i-1 by the direction number of the lowest
      // zero bit of i-1 (Antonov & Saleev).
      int c = 0;
      for (unsigned value = static_cast<unsigned>(i - 1); value & 1u; value >>= 1) ++c;
      for (int d = 0; d < dims; ++d) {
        x[static_cast<std::size_t>(d)] ^=
            v[static_cast<std::size_t>(d)][static_cast<std::size_t>(c)];
      }
    }
    for (int d = 0; d < dims; ++d) {
      points[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)] =
          static_cast<double>(x[static_cast<std::size_t>(d)] ^ shift[static_cast<std::size_t>(d)]) *
          kScale;
    }
  }
  return points;
}

}  // namespace softdrone

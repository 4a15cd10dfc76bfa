#pragma once
// Sample designs for studies: full grids, Latin hypercubes and Sobol sequences, all
// deterministic given their seed. Points are in the unit cube; studies map them onto
// parameter ranges or level lists.
#include <cstdint>
#include <vector>

namespace softdrone {

// The largest dimension sobol_points accepts (boost::random::sobol has 3667; studies keep the
// 10 whose stratification the tests check).
inline constexpr int kSobolMaxDimension = 10;

// All combinations of the level indices, LEVEL_COUNTS[j] levels in dimension j; row i is the
// i-th combination in row-major order (the last dimension varies fastest).
// #combinations by #dims list of level indices.
std::vector<std::vector<int>> full_grid(const std::vector<int>& level_counts);

// COUNT points of a Latin hypercube in [0,1)^DIMS: every dimension's COUNT strata hold exactly
// one point, placed uniformly at random inside its stratum. Deterministic in SEED.
std::vector<std::vector<double>> latin_hypercube(int count, int dims, std::uint64_t seed);

// The first COUNT points of the DIMS-dimensional Sobol sequence (Gray-code order, point 0 is the
// origin) with a random digital shift drawn from SEED (SEED = 0: no shift, the plain sequence).
// The shift keeps every (t, m, s)-net property of the sequence. DIMS <= kSobolMaxDimension.
std::vector<std::vector<double>> sobol_points(int count, int dims, std::uint64_t seed);

}  // namespace softdrone

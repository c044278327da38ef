#pragma once
// Random test data for identity checks: standard normal scalars, vectors and
// matrices from a seeded std::mt19937_64.  Claim files draw their random
// POINTS, coefficients and test functions through these (and geometry's
// random_point / random_vector / random_orthogonal / random_frame); they
// never draw the Brownian increments of a path themselves — paths run on the
// stochastic engine (run_ensemble / run_coupled_ensemble), whose increments
// are a pure function of (seed, path, step).  A test enforces this
// (verify/tests: claim files spell no normal_distribution, Philox or
// Scheme::step).
#include <random>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::verify::sampling {

/// One standard normal variate.
inline double normal(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  return n01(rng);
}

/// n independent standard normals.
inline VecX normal_vector(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> n01;
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = n01(rng);
  return v;
}

/// rows × cols independent standard normals, filled column by column.
inline MatX normal_matrix(std::mt19937_64& rng, int rows, int cols) {
  std::normal_distribution<double> n01;
  MatX m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = n01(rng);
  return m;
}

}  // namespace nhdiff::verify::sampling

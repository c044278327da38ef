// The independent route of hv_dec / sasaki_metric (claims_geometry_common.hpp):
// the Koszul formula with ∂μ by central differences agrees with the
// library's AD Christoffel symbols to O(h²), its measured truncation bounds
// its error, and it tells a sign-flipped connector apart.
#include <gtest/gtest.h>

#include <random>

#include "claims_geometry_common.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"

namespace {
using namespace nhdiff;
using namespace nhdiff::geometry;
using namespace nhdiff::verify;

TEST(KoszulFd, AgreesWithChristoffelAtSecondOrderAndItsTruncationBoundsTheError) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 10; ++i) {
    const int n = geo::sample_dim(i);
    geo::TQPoint p = geo::sample_tq(n, rng);
    const VecX A = random_vector(n, rng);
    const VecX G = connector(p.g, p.q, p.v, join<double>(A, VecX(VecX::Zero(n))));
    double ch1 = 0, ch2 = 0;
    const double e1 = max_abs(VecX(geo::koszul_fd_contract(p.g, p.q, p.v, A, 1e-3, ch1) - G));
    const double e2 = max_abs(VecX(geo::koszul_fd_contract(p.g, p.q, p.v, A, 1e-4, ch2) - G));
    const double amp = geo::koszul_amplification(p.g(p.q), p.v, A);
    EXPECT_GT(e1, 30 * e2) << "not second order, n = " << n;  // ideal ratio 100
    EXPECT_LE(e1 / amp, 10 * ch1) << n;                       // the claims' tolerance rule
    EXPECT_LE(e2 / amp, 10 * (ch2 + max_abs(p.g(p.q)) * tol::kEps / 1e-4)) << n;
    // A sign-flipped connector is far outside that bound.
    EXPECT_GT(max_abs(VecX(-G - geo::koszul_fd_contract(p.g, p.q, p.v, A, 1e-4, ch2))) / amp,
              1e3 * 10 * ch2);
  }
}

}  // namespace

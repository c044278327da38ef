// A downstream program using the installed nhdiff package.
#include <cmath>
#include <iostream>
#include <nhdiff/geometry/metric.hpp>

struct Flat {
  int dim() const { return 2; }
  template <class S>
  nhdiff::Mat<S> operator()(const nhdiff::Vec<S>& q) const {
    nhdiff::Mat<S> m(2, 2);
    m << S(1.0) + q(1) * q(1), S(0.0), S(0.0), S(1.0);
    return m;
  }
};

int main() {
  nhdiff::VecX q(2);
  q << 0.1, 0.7;
  auto G = nhdiff::geometry::christoffel(Flat{}, q);
  // Γ^0_01 = ½ μ^00 ∂_1 μ_00 = q1 / (1 + q1²).
  const double expected = 0.7 / (1 + 0.49);
  std::cout << G(0, 0, 1) << "\n";
  return std::abs(G(0, 0, 1) - expected) < 1e-14 ? 0 : 1;
}

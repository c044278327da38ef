// Your own metric as a templated functor -> Christoffel symbols and curvature.
#include <cmath>
#include <cstdio>
#include <nhdiff/geometry/metric.hpp>

struct Torus {  // torus of revolution, radii R = 2, r = 1, coordinates (theta, phi)
  int dim() const { return 2; }
  template <class S>
  nhdiff::Mat<S> operator()(const nhdiff::Vec<S>& q) const {
    using std::cos;
    nhdiff::Mat<S> mu = nhdiff::Mat<S>::Identity(2, 2);
    mu(1, 1) = (2.0 + cos(q(0))) * (2.0 + cos(q(0)));
    return mu;
  }
};

int main() {
  using namespace nhdiff;
  VecX q(2);
  q << 0.7, 1.3;
  Tensor3<double> G = geometry::christoffel(Torus{}, q);   // G(i, j, k) = Γ^i_jk
  double K = geometry::scalar_curvature(Torus{}, q) / 2;   // Gaussian curvature
  double K_exact = std::cos(q(0)) / (2 + std::cos(q(0)));  // cos θ / (r (R + r cos θ))
  double G_exact = (2 + std::cos(q(0))) * std::sin(q(0));  // Γ^θ_φφ
  std::printf("Gamma^theta_phiphi = %.15f (exact %.15f)\nK = %.15f (exact %.15f)\n", G(0, 1, 1),
              G_exact, K, K_exact);
  return std::abs(K - K_exact) < 1e-12 && std::abs(G(0, 1, 1) - G_exact) < 1e-12 ? 0 : 1;
}

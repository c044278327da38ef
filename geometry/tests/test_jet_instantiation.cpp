// Every public geometry template instantiated with ceres::Jet<double, 4>
// (explicit instantiation: a compile-time check), plus a value check that
// Jet derivatives through the main templates equal the Dual ones.
#include <gtest/gtest.h>

#include "nhdiff/geometry/chart.hpp"
#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"

namespace nhdiff::geometry {
using J4 = ceres::Jet<double, 4>;
using RM = RandomMetric;
template Mat<J4> metric_matrix<J4, RM>(const RM&, const Vec<J4>&);
template Mat<J4> metric_inverse<J4, RM>(const RM&, const Vec<J4>&);
template Tensor3<J4> metric_derivatives<J4, RM>(const RM&, const Vec<J4>&);
template Tensor3<J4> christoffel<J4, RM>(const RM&, const Vec<J4>&);
template Tensor4<J4> riemann<J4, RM>(const RM&, const Vec<J4>&);
template Mat<J4> ricci<J4, RM>(const RM&, const Vec<J4>&);
template J4 scalar_curvature<J4, RM>(const RM&, const Vec<J4>&);
template J4 sectional_curvature<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&, const Vec<J4>&);
template J4 volume_density<J4, RM>(const RM&, const Vec<J4>&);
template Vec<J4> covariant_derivative<J4, RM, RandomVectorField, RandomVectorField>(
    const RM&, const RandomVectorField&, const RandomVectorField&, const Vec<J4>&);
template J4 divergence<J4, RM, RandomVectorField>(const RM&, const RandomVectorField&,
                                                  const Vec<J4>&);
template Vec<J4> horizontal_lift<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&, const Vec<J4>&);
template Vec<J4> connector<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&, const Vec<J4>&);
template HVSplit<J4> hv_dec<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&, const Vec<J4>&);
template Mat<J4> horizontal_projector<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template Mat<J4> vertical_projector<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template Mat<J4> sasaki_metric<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template Mat<J4> omega_by_exterior_derivative<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template Mat<J4> riemannian_omega<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template J4 omega_expression<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&, const Vec<J4>&,
                                     const Vec<J4>&);
template J4 liouville_volume_density<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template Vec<J4> frame_horizontal_lift<J4, RM>(const RM&, const Vec<J4>&, const Mat<J4>&,
                                               const Vec<J4>&);
template Vec<J4> canonical_horizontal_field<J4, RM>(const RM&, const Vec<J4>&, int);
template Mat<J4> canonical_horizontal_fields<J4, RM>(const RM&, const Vec<J4>&);
template Mat<J4> frame_connection_form<J4, RM>(const RM&, const Vec<J4>&, const Vec<J4>&);
template Vec<J4> reorthonormalize<J4, RM>(const RM&, const Vec<J4>&);
template J4 frame_defect<J4, RM>(const RM&, const Vec<J4>&);
template Mat<J4> lie::matrix_exp<J4>(const Mat<J4>&);
template Mat<J4> lie::SO3::exp<J4>(const Vec<J4>&) const;
template Vec<J4> lie::SO3::log<J4>(const Mat<J4>&) const;
template Mat<J4> lie::SE3::exp<J4>(const Vec<J4>&) const;
template Vec<J4> lie::SE3::log<J4>(const Mat<J4>&) const;
template Mat<J4> lie::SE2::exp<J4>(const Vec<J4>&) const;
template Vec<J4> lie::SE2::log<J4>(const Mat<J4>&) const;
template Mat<J4> lie::SO2::exp<J4>(const Vec<J4>&) const;
template Vec<J4> lie::SO2::log<J4>(const Mat<J4>&) const;
template Mat<J4> SasakiMetric<RM>::operator()<J4>(const Vec<J4>&) const;
template Mat<J4> SphereStereographic::operator()<J4>(const Vec<J4>&) const;
template Mat<J4> HyperbolicHalfPlane::operator()<J4>(const Vec<J4>&) const;
template Vec<J4> StereographicTransition::operator()<J4>(int, int, const Vec<J4>&) const;
}  // namespace nhdiff::geometry

using namespace nhdiff;
using namespace nhdiff::geometry;

TEST(JetInstantiation, JetAndDualDerivativesAgree) {
  // Same arithmetic, different AD types: agreement to a few ulp of O(1)
  // entries (1e-13 allows for the Christoffel and Pfaffian expressions).
  std::mt19937_64 rng(71);
  RandomMetric g = RandomMetric::sample(3, rng);
  VecX q = random_point(3, rng), v = random_vector(3, rng);
  VecX x = join<double>(q, v);
  auto f = [&](const auto& y) {
    using S = typename std::decay_t<decltype(y)>::Scalar;
    Vec<S> qq = y.head(3), vv = y.tail(3);
    Mat<S> W = sasaki_metric(g, qq, vv);
    Vec<S> out(2);
    out(0) = W(0, 4);
    out(1) = liouville_volume_density(g, qq, vv) + contract(christoffel(g, qq), vv, vv)(1);
    return out;
  };
  MatX Jd = ad::jacobian(f, x), Jj = ad::jacobian_jet(f, x);
  EXPECT_LT((Jd - Jj).cwiseAbs().maxCoeff(), 1e-13 * (1 + Jd.cwiseAbs().maxCoeff()));
}

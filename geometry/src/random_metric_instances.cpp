// Explicit instantiations of the metric machinery for RandomMetric at the
// common scalar types (see the extern declarations in random_metric.hpp).
#include "nhdiff/geometry/random_metric.hpp"

namespace nhdiff::geometry {
#define NHDIFF_RM_OP(S) template Mat<S> RandomMetric::operator()<S>(const Vec<S>&) const;
#define NHDIFF_RM_METRIC(S)                                                            \
  template Mat<S> metric_matrix<S, RandomMetric>(const RandomMetric&, const Vec<S>&);  \
  template Mat<S> metric_inverse<S, RandomMetric>(const RandomMetric&, const Vec<S>&); \
  template Tensor3<S> metric_derivatives<S, RandomMetric>(const RandomMetric&, const Vec<S>&);
#define NHDIFF_RM_CHRISTOFFEL(S) \
  template Tensor3<S> christoffel<S, RandomMetric>(const RandomMetric&, const Vec<S>&);
#include "nhdiff/geometry/detail/random_metric_instances.inc"
template Tensor4<double> riemann<double, RandomMetric>(const RandomMetric&, const VecX&);
}  // namespace nhdiff::geometry

#pragma once
// A system's data as the objects geometry/ and constrained_diffusion.hpp
// take: the metric μ as a geometry::Metric, and D = ker Φ as annihilating
// forms (dim(), rank_codim(), operator()(q) → Φ(q)).  One adapter each, for
// every kind of system (issue 21 item 7):
//   SystemMetric<Sys>     μ of any system with metric<S>(q) (Chaplygin or not);
//   ConnectionForms<Sys>  the rows of a Chaplygin system's connection A (k × n);
//   ConstraintForms<Sys>  the rows of a non-holonomic system's Φ ((n − r) × n).
// Old names kept for one release: NHMetric (nonholonomic.hpp) = SystemMetric,
// AnnihilatorOf (systems/snakeboard.hpp) = ConstraintForms.
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

/// μ of a system as a geometry::Metric object on Q.
template <class Sys>
struct SystemMetric {
  const Sys& sys;
  int dim() const { return sys.dim_q(); }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    return sys.template metric<S>(q);
  }
};

/// D = ker A of a Chaplygin system as annihilating forms (the rows of the
/// connection matrix).
template <class Sys>
struct ConnectionForms {
  const Sys& sys;
  int dim() const { return sys.dim_q(); }
  int rank_codim() const { return sys.dim_group(); }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    return sys.template connection<S>(q);
  }
};

/// D = ker Φ of a non-holonomic system (concepts.hpp: rank(),
/// constraint_forms<S>(q)) as annihilating forms.
template <class Sys>
struct ConstraintForms {
  const Sys& sys;
  int dim() const { return sys.dim_q(); }
  int rank_codim() const { return sys.dim_q() - sys.rank(); }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    return sys.template constraint_forms<S>(q);
  }
};

}  // namespace nhdiff::mechanics

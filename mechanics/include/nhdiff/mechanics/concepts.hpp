#pragma once
// The system descriptions the mechanics layer accepts, as C++20 concepts.
//
// A user describes a system once, as a type with a few generic members
// templated on the scalar S (double, ad::Dual<…>, nested duals, Ceres Jets:
// every S the library instantiates), in a chart q of Q:
//
//   NonholonomicSystem<Sys, S>      (Q, μ, D) with D given by one-forms:
//     int dim_q() const                       n = dim Q
//     Mat<S> metric<S>(const Vec<S>& q)       μ(q), n × n, symmetric positive definite
//     and either
//       int rank() const;  Mat<S> constraint_forms<S>(q)   Φ(q), (n − rank) × n, D = ker Φ
//     or the Chaplygin form below (D = ker A).
//
//   ChaplyginSystem<Sys, S>         a G-Chaplygin system in a trivialising
//     chart q = (x, f), x the first dim_base() coordinates (base M = Q/G):
//     int dim_q(), dim_base(), dim_group() const
//     Mat<S> metric<S>(q)                     μ(q)
//     Mat<S> connection<S>(q)                 A(q), k × n: the connection form,
//                                             D = ker A (k = dim_group)
//     Mat<S> generators<S>(q)                 ξ_Q(q), n × k: the action's
//                                             infinitesimal generators
//     (a description by spanning fields of D instead of A: wrap the type in
//     ConnectionFromDistribution, chaplygin.hpp, which builds A.)
//
//   NonholonomicSymmetricSystem<Sys, S>   a NonholonomicSystem with a symmetry
//     that need not be Chaplygin (D ∩ V ≠ 0, the snakeboard; nh_symmetry.hpp):
//     int dim_group() const; Mat<S> action_generators<S>(q) (n × m);
//     std::vector<int> base_indices() const.
//
// What is not geometry — names of the coordinates, which are periodic and
// with what period (BaseTopology), parameters with defaults and validation —
// is stated once next to the type in a ChaplyginDescription
// (system_info.hpp), from which `chaplygin_system_info` derives the registry
// entry.  From the type alone the library derives Π, ∇^nh, C, C^Ω, P and the
// Lagrange–d'Alembert dynamics (nonholonomic.hpp; a Chaplygin type through
// AsNonholonomic below), the connection's curvature, J, μ0, Ξ, Ω_nh, β, the
// drift b, the measure verdict and density (chaplygin.hpp, chaplygin_model.hpp,
// measure.hpp), and constrained Brownian motion (constrained_brownian.hpp).
// The library's entry points static_assert these concepts, so a type that
// lacks a member fails to compile with the concept's name in the message.
#include <concepts>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

namespace detail {
template <class Sys, class S>
concept HasMetric = requires(const Sys& sys, const Vec<S>& q) {
  { sys.dim_q() } -> std::convertible_to<int>;
  { sys.template metric<S>(q) } -> std::convertible_to<Mat<S>>;
};
template <class Sys, class S>
concept HasConstraintForms = requires(const Sys& sys, const Vec<S>& q) {
  { sys.rank() } -> std::convertible_to<int>;
  { sys.template constraint_forms<S>(q) } -> std::convertible_to<Mat<S>>;
};
template <class Sys, class S>
concept HasConnection = requires(const Sys& sys, const Vec<S>& q) {
  { sys.dim_base() } -> std::convertible_to<int>;
  { sys.dim_group() } -> std::convertible_to<int>;
  { sys.template connection<S>(q) } -> std::convertible_to<Mat<S>>;
  { sys.template generators<S>(q) } -> std::convertible_to<Mat<S>>;
};
}  // namespace detail

template <class Sys, class S = double>
concept ChaplyginSystem = detail::HasMetric<Sys, S> && detail::HasConnection<Sys, S>;

template <class Sys, class S = double>
concept NonholonomicSystem = detail::HasMetric<Sys, S> &&
    (detail::HasConstraintForms<Sys, S> || ChaplyginSystem<Sys, S>);

template <class Sys, class S = double>
concept NonholonomicSymmetricSystem = NonholonomicSystem<Sys, S> &&
    requires(const Sys& sys, const Vec<S>& q) {
  { sys.dim_group() } -> std::convertible_to<int>;
  { sys.template action_generators<S>(q) } -> std::convertible_to<Mat<S>>;
  { sys.base_indices() } -> std::convertible_to<std::vector<int>>;
};

/// A Chaplygin description read as a plain non-holonomic system (the
/// one-forms of D are the rows of the connection form A: D = ker A), so
/// that every routine of nonholonomic.hpp applies to it.
template <class Sys>
struct AsNonholonomic {
  Sys sys;
  int dim_q() const { return sys.dim_q(); }
  int rank() const { return sys.dim_base(); }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return sys.template metric<S>(q);
  }
  template <class S>
  Mat<S> constraint_forms(const Vec<S>& q) const {
    return sys.template connection<S>(q);
  }
};

}  // namespace nhdiff::mechanics

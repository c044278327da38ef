#pragma once
// A G-Chaplygin system (concepts.hpp, ChaplyginSystem) behind one type that
// the library compiles its constructions for once: ErasedChaplygin holds the
// user's system and, for each scalar of the library's list, pointers to its
// metric, connection and generators at that scalar.  A user's translation
// unit then instantiates only those functions (erase_chaplygin below); the
// derived constructions — the Chaplygin model, the measure verdict,
// constrained Brownian motion on both engines — are compiled inside the
// library (mechanics/src/system_info*.cpp), and reach the user's functions
// through one indirect call per evaluation (issue 21 item 5).
//
// The list (every scalar at which the library's constructions evaluate a
// Chaplygin system; a construction that asks for another one fails to
// compile in the library, by the static_assert below):
//   double, ad::Dual<double>, ad::Dual<ad::Dual<double>>  (the scalar
//     routes: AD of β, b, the curvature, the density; the type-erased SDE),
//   simd::Batch, ad::Dual<simd::Batch>                    (the batch engine's
//     constrained Brownian motion, when the system declares
//     `static constexpr bool simd_lanes = true;`: its functions then compile
//     for SIMD lanes, with no branch on a coordinate value).
#include <memory>
#include <type_traits>
#include <utility>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/concepts.hpp"
#include "nhdiff/stochastic/simd.hpp"

namespace nhdiff::mechanics {

namespace erased_detail {
template <class S>
struct Fns {
  Mat<S> (*metric)(const void*, const Vec<S>&) = nullptr;
  Mat<S> (*connection)(const void*, const Vec<S>&) = nullptr;
  Mat<S> (*generators)(const void*, const Vec<S>&) = nullptr;
};
template <class T>
inline constexpr bool always_false = false;
template <class Sys>
concept DeclaresLanes = requires {
  Sys::simd_lanes;
}
&&Sys::simd_lanes;

template <class S, class Sys>
Fns<S> fns() {
  Fns<S> f;
  f.metric = [](const void* p, const Vec<S>& q) {
    return Mat<S>(static_cast<const Sys*>(p)->template metric<S>(q));
  };
  f.connection = [](const void* p, const Vec<S>& q) {
    return Mat<S>(static_cast<const Sys*>(p)->template connection<S>(q));
  };
  f.generators = [](const void* p, const Vec<S>& q) {
    return Mat<S>(static_cast<const Sys*>(p)->template generators<S>(q));
  };
  return f;
}
}  // namespace erased_detail

/// A Chaplygin system of any type, at the library's scalars (see above).
/// Copies share the held system.
class ErasedChaplygin {
 public:
  using D1 = ad::Dual<double>;
  using D2 = ad::Dual<ad::Dual<double>>;
  using B = simd::Batch;
  using DB = ad::Dual<simd::Batch>;
  /// The batch engine's model is compiled for this type; whether the held
  /// system takes SIMD lanes is lanes() (the registry attaches the batch
  /// hook only then).
  static constexpr bool simd_lanes = true;

  ErasedChaplygin() = default;

  int dim_q() const { return n_; }
  int dim_base() const { return m_; }
  int dim_group() const { return k_; }
  /// Whether the held system declared simd_lanes (its functions take Batch).
  bool lanes() const { return static_cast<bool>(b_.metric); }

  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return table<S>().metric(sys_.get(), q);
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    return table<S>().connection(sys_.get(), q);
  }
  template <class S>
  Mat<S> generators(const Vec<S>& q) const {
    return table<S>().generators(sys_.get(), q);
  }

  template <class Sys>
  friend ErasedChaplygin erase_chaplygin(Sys sys);

 private:
  template <class S>
  const erased_detail::Fns<S>& table() const {
    if constexpr (std::is_same_v<S, double>) {
      return d0_;
    } else if constexpr (std::is_same_v<S, D1>) {
      return d1_;
    } else if constexpr (std::is_same_v<S, D2>) {
      return d2_;
    } else if constexpr (std::is_same_v<S, B>) {
      if (!b_.metric) throw_no_lanes();
      return b_;
    } else if constexpr (std::is_same_v<S, DB>) {
      if (!db_.metric) throw_no_lanes();
      return db_;
    } else {
      static_assert(erased_detail::always_false<S>,
                    "ErasedChaplygin: the library evaluates a Chaplygin system at a scalar that "
                    "is not in its list (erased_chaplygin.hpp); add it there");
    }
  }
  [[noreturn]] void throw_no_lanes() const;

  std::shared_ptr<const void> sys_;
  int n_ = 0, m_ = 0, k_ = 0;
  erased_detail::Fns<double> d0_;
  erased_detail::Fns<D1> d1_;
  erased_detail::Fns<D2> d2_;
  erased_detail::Fns<B> b_;
  erased_detail::Fns<DB> db_;
};

/// The system `sys` (a ChaplyginSystem type) behind ErasedChaplygin: its
/// metric, connection and generators instantiated at the library's scalars
/// (the SIMD ones only when Sys declares simd_lanes = true).
template <class Sys>
ErasedChaplygin erase_chaplygin(Sys sys) {
  static_assert(ChaplyginSystem<Sys>,
                "erase_chaplygin: the type must model mechanics::ChaplyginSystem (concepts.hpp)");
  ErasedChaplygin e;
  e.n_ = sys.dim_q();
  e.m_ = sys.dim_base();
  e.k_ = sys.dim_group();
  e.sys_ = std::make_shared<const Sys>(std::move(sys));
  e.d0_ = erased_detail::fns<double, Sys>();
  e.d1_ = erased_detail::fns<ErasedChaplygin::D1, Sys>();
  e.d2_ = erased_detail::fns<ErasedChaplygin::D2, Sys>();
  if constexpr (erased_detail::DeclaresLanes<Sys>) {
    e.b_ = erased_detail::fns<ErasedChaplygin::B, Sys>();
    e.db_ = erased_detail::fns<ErasedChaplygin::DB, Sys>();
  }
  return e;
}

}  // namespace nhdiff::mechanics

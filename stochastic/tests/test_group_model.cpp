// Group models (group_model.hpp) and the Lie-group schemes of the batch
// engine (lie-euler, rkmk in batch_schemes.hpp): the exponentials against
// the library's Padé exponential, the kernels against the type-erased
// Lie schemes step by step, the law of Lie–Euler on SO(3) against its exact
// expectation, and the refusal for a model without group structure.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/batch_kernel_scheme.hpp"
#include "nhdiff/stochastic/group_model.hpp"
#include "nhdiff/stochastic/schemes.hpp"
#include "nhdiff/stochastic/static_sde.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;
using nhdiff::simd::Batch;

namespace {

template <class S>
GroupMatrix<S, 3> hat3(const S& a, const S& b, const S& c) {
  GroupMatrix<S, 3> m;
  m << S(0.0), -c, b, c, S(0.0), -a, -b, a, S(0.0);
  return m;
}

// Isotropic Brownian motion on SO(3): δR = R Σ_j σ Ê_j δW^j.
struct So3Bm : LeftInvariantModel<So3Bm, 3, 3, GroupKind::so3> {
  double sigma = 0.8;
  template <class S, class T>
  GroupMatrix<S, 3> drift_algebra(const T&, const GroupMatrix<S, 3>&) const {
    return hat3(S(0.0), S(0.0), S(0.0));
  }
  template <class S, class T>
  GroupMatrix<S, 3> noise_algebra(const T&, const GroupMatrix<S, 3>&, int j) const {
    return hat3(S(j == 0 ? sigma : 0.0), S(j == 1 ? sigma : 0.0), S(j == 2 ? sigma : 0.0));
  }
};

// Fields that depend on g and t (so that left and right multiplication, or
// a stage at the wrong point, give different numbers), for the step-by-step
// comparison with the type-erased schemes; the general (Taylor) exponential.
struct So3Varying : LeftInvariantModel<So3Varying, 3, 2> {
  template <class S, class T>
  GroupMatrix<S, 3> drift_algebra(const T& t, const GroupMatrix<S, 3>& g) const {
    return hat3(S(0.3) * g(0, 1), S(0.2 * t) + g(2, 0), S(-0.4) + g(1, 1));
  }
  template <class S, class T>
  GroupMatrix<S, 3> noise_algebra(const T&, const GroupMatrix<S, 3>& g, int j) const {
    if (j == 0) return hat3(S(0.5) + 0.3 * g(0, 2), S(0.1) * g(1, 0), S(0.0));
    return hat3(S(0.0), S(0.2), S(0.6) - 0.2 * g(2, 2));
  }
};

struct TraceOver3 {
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> operator()(const T&, const Eigen::Matrix<S, 9, 1>& x) const {
    // (tr R / 3, ‖RᵀR − I‖²_F)
    const GroupMatrix<S, 3> R = group::unvec<3>(x);
    S d = S(0.0);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        S v = R(0, a) * R(0, b) + R(1, a) * R(1, b) + R(2, a) * R(2, b) - (a == b ? 1.0 : 0.0);
        d += v * v;
      }
    return Eigen::Matrix<S, 2, 1>((R(0, 0) + R(1, 1) + R(2, 2)) * (1.0 / 3.0), d);
  }
};

Eigen::Matrix<double, 9, 1> vec_identity() {
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  x(0) = x(4) = x(8) = 1.0;
  return x;
}

// The erased System of a group model with its Lie structure, for the
// type-erased lie-euler and rkmk.
template <class M>
System erased_with_lie(const M& m) {
  System sys = to_system<false>(m, "group");
  LieStructure L;
  L.N = 3;
  L.drift = [m](double t, const MatX& g, MatX& xi0) {
    xi0 = m.drift_algebra(t, GroupMatrix<double, 3>(g));
  };
  L.noise = [m](double t, const MatX& g, std::vector<MatX>& xi) {
    xi.resize(M::noise_dim);
    for (int j = 0; j < M::noise_dim; ++j) xi[j] = m.noise_algebra(t, GroupMatrix<double, 3>(g), j);
  };
  L.exp = lie_exp;
  sys.lie = std::move(L);
  return sys;
}

// A model without group structure.
struct Flat {
  static constexpr int dim = 1, noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::stratonovich;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(0.0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.0));
  }
};
}  // namespace

static_assert(GroupSdeModel<So3Bm> && BatchSdeModel<So3Bm> && StaticSde<So3Bm>);
static_assert(GroupSdeModel<So3Varying>);

// Rodrigues (so3) and Taylor with scaling and squaring (general) against
// the Padé exponential of lie_exp, from θ = 1e-9 to 20 (the series branch,
// the switch at 1e-3, and up to five squarings); relative 1e-13 (a few
// dozen roundings of O(1) products, squared up to five times).
TEST(GroupModel, ExponentialsAgreeWithPadeAcrossScales) {
  std::mt19937_64 gen(3);
  std::normal_distribution<double> N01;
  double worst_r = 0, worst_t = 0;
  for (double scale : {1e-9, 1e-4, 9e-4, 1.1e-3, 0.3, 1.0, 3.0, 7.0, 20.0}) {
    for (int k = 0; k < 20; ++k) {
      Eigen::Vector3d w(N01(gen), N01(gen), N01(gen));
      w *= scale / w.norm();
      const GroupMatrix<double, 3> A = hat3(w(0), w(1), w(2));
      const MatX ref = lie_exp(MatX(A));
      const double nr = ref.norm();
      worst_r = std::max(worst_r, (MatX(group::so3_exp<double>(A)) - ref).norm() / nr);
      worst_t = std::max(worst_t, (MatX(group::taylor_exp<double, 3>(A)) - ref).norm() / nr);
    }
  }
  EXPECT_LT(worst_r, 1e-13);
  EXPECT_LT(worst_t, 1e-13);
  // A non-skew 4×4 (the general kind is for any matrix group).
  for (double scale : {0.1, 2.0, 15.0}) {
    GroupMatrix<double, 4> A;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) A(r, c) = scale * N01(gen) / 4;
    const MatX ref = lie_exp(MatX(A));
    EXPECT_LT((MatX(group::taylor_exp<double, 4>(A)) - ref).norm() / ref.norm(), 1e-13) << scale;
  }
}

// The closed forms of SE(2) and SE(3) against the Padé exponential, from
// rotation angles 1e-9 to 20 (both sides of the series switch) with O(1)
// translations; relative 1e-13, as above.
TEST(GroupModel, SeClosedFormsAgreeWithPade) {
  std::mt19937_64 gen(9);
  std::normal_distribution<double> N01;
  double w2 = 0, w3 = 0;
  for (double scale : {0.0, 1e-9, 1e-4, 9e-4, 1.1e-3, 0.3, 1.0, 3.0, 7.0, 20.0}) {
    for (int k = 0; k < 20; ++k) {
      GroupMatrix<double, 3> A = GroupMatrix<double, 3>::Zero();
      const double w = scale * (N01(gen) > 0 ? 1 : -1);
      A(0, 1) = -w;
      A(1, 0) = w;
      A(0, 2) = N01(gen);
      A(1, 2) = N01(gen);
      const MatX r2 = lie_exp(MatX(A));
      w2 = std::max(w2, (MatX(group::se2_exp<double>(A)) - r2).norm() / r2.norm());
      Eigen::Vector3d om(N01(gen), N01(gen), N01(gen));
      om *= scale / om.norm();
      GroupMatrix<double, 4> B = GroupMatrix<double, 4>::Zero();
      B.topLeftCorner<3, 3>() = hat3(om(0), om(1), om(2));
      B(0, 3) = N01(gen);
      B(1, 3) = N01(gen);
      B(2, 3) = N01(gen);
      const MatX r3 = lie_exp(MatX(B));
      w3 = std::max(w3, (MatX(group::se3_exp<double>(B)) - r3).norm() / r3.norm());
    }
  }
  EXPECT_LT(w2, 1e-13);
  EXPECT_LT(w3, 1e-13);
}

// On SIMD lanes each lane is its own exponential, even when the lanes need
// different squaring counts (the chunk takes the largest).
TEST(GroupModel, ExponentialOnLanesEqualsEachLane) {
  constexpr int W = simd::kWidth;
  double a[W], b[W], c[W];
  for (int l = 0; l < W; ++l) a[l] = 0.1 + 2.5 * l, b[l] = -0.3 * l, c[l] = 1e-5 * (l + 1);
  const GroupMatrix<Batch, 3> A =
      hat3(Batch::load_unaligned(a), Batch::load_unaligned(b), Batch::load_unaligned(c));
  const GroupMatrix<Batch, 3> Er = group::so3_exp<Batch>(A), Et = group::taylor_exp<Batch, 3>(A);
  for (int l = 0; l < W; ++l) {
    const MatX ref = lie_exp(MatX(hat3(a[l], b[l], c[l])));
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) {
        EXPECT_NEAR(Er(r, q).get(l), ref(r, q), 1e-14) << "lane " << l;
        EXPECT_NEAR(Et(r, q).get(l), ref(r, q), 1e-13) << "lane " << l;
      }
  }
}

// The embedding fields of LeftInvariantModel are vec(g ξ): checked by hand.
TEST(GroupModel, EmbeddingFieldsAreGTimesTheAlgebraFields) {
  const So3Varying m;
  GroupMatrix<double, 3> g = group::so3_exp<double>(hat3(0.3, -0.7, 1.1));
  Eigen::Matrix<double, 9, 1> x;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) x(r + 3 * c) = g(r, c);
  const auto a = m.drift(0.4, x);
  const auto B = m.noise(0.4, x);
  const Eigen::Matrix3d v0 = g * m.drift_algebra(0.4, g), v1 = g * m.noise_algebra(0.4, g, 1);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(a(r + 3 * c), v0(r, c), 1e-15);
      EXPECT_NEAR(B(r + 3 * c, 1), v1(r, c), 1e-15);
    }
}

// The batch kernels at S = double against the type-erased lie-euler and
// rkmk, step by step with the same increments, on fields that depend on g
// and t (a left instead of a right product, or the second stage at the
// wrong point, would differ at O(h)): 1e-14 (the exponentials differ by
// rounding: Taylor here, Padé there).
TEST(GroupModel, KernelsEqualTheTypeErasedLieSchemesStepByStep) {
  const So3Varying m;
  const System sys = erased_with_lie(m);
  std::mt19937_64 gen(5);
  std::normal_distribution<double> N01;
  for (const char* name : {"lie-euler", "rkmk"}) {
    const auto erased = make_scheme(name);
    const auto kernel = kernel_scheme(m, parse_batch_scheme(name));
    VecX x1 = vec_identity(), x2 = x1;
    Workspace ws1, ws2;
    Increment inc;
    inc.resize(2, false, false);
    double t = 0.0, worst = 0.0;
    const double h = 0.02;
    for (int s = 0; s < 100; ++s) {
      for (int j = 0; j < 2; ++j) inc.dW(j) = std::sqrt(h) * N01(gen);
      erased->step(sys, SchemeOptions{}, t, h, inc, x1, ws1);
      kernel->step(sys, SchemeOptions{}, t, h, inc, x2, ws2);
      t += h;
      worst = std::max(worst, (x1 - x2).cwiseAbs().maxCoeff());
    }
    ASSERT_TRUE(std::isfinite(worst));
    EXPECT_LT(worst, 1e-13) << name;
    const GroupMatrix<double, 3> g = group::unvec<3>(Eigen::Matrix<double, 9, 1>(x2));
    EXPECT_LT((g.transpose() * g - Eigen::Matrix3d::Identity()).norm(), 1e-13) << name;
  }
}

// Lie–Euler on SO(3) Brownian motion: each step multiplies E R by
// E exp(hat ω), ω ~ N(0, s² I), s² = σ²h, which by isotropy is
// ((1 + 2 E cos|ω|)/3) I with E cos|ω| = (1 − s²) e^{−s²/2}; so
// E tr R_T / 3 = c^n exactly for the scheme (no bias term: the budget is
// 4 standard errors alone).  RKMK has constant fields here, so it is the
// same map.  Both stay on the group (mean squared defect at rounding).
TEST(GroupModel, LieEulerOnSo3HasItsExactExpectationOnLanes) {
  const So3Bm m;
  EnsembleOptions o;
  o.paths = 20000;
  o.steps = 20;
  o.t_end = 1.0;
  o.seed = 17;
  o.threads = 2;
  o.batch = 256;
  const double s2 = m.sigma * m.sigma * o.t_end / o.steps;
  const double c = (1.0 + 2.0 * (1.0 - s2) * std::exp(-0.5 * s2)) / 3.0;
  const double want = std::pow(c, o.steps);
  for (BatchScheme s : {BatchScheme::lie_euler, BatchScheme::rkmk}) {
    const EnsembleResult r = run_batch_ensemble(m, vec_identity(), o, s, TraceOver3{});
    const double se = r.stderr_(0, 0);
    ASSERT_TRUE(std::isfinite(r.mean(0, 0)) && se > 0) << to_string(s);
    EXPECT_LT(std::abs(r.mean(0, 0) - want), 4 * se) << to_string(s) << " mean " << r.mean(0, 0);
    EXPECT_LT(r.mean(0, 1), 1e-26) << to_string(s);
    EXPECT_EQ(r.survivors[0], o.paths);
  }
  // Euler–Heun on the embedding leaves the group: its defect is O(h) per
  // path, far above rounding (the power of the defect column).
  const EnsembleResult e =
      run_batch_ensemble(m, vec_identity(), o, BatchScheme::euler_heun, TraceOver3{});
  EXPECT_GT(e.mean(0, 1), 1e-8);
}

TEST(GroupModel, LieSchemesRefuseAModelWithoutGroupStructure) {
  static_assert(!GroupSdeModel<Flat>);
  BatchOptions o;
  o.paths = 16;
  o.block = 16;
  o.scheme = BatchScheme::lie_euler;
  try {
    (void)run_batch_ensemble(Flat{}, Eigen::Matrix<double, 1, 1>(0.0), o);
    ADD_FAILURE() << "lie-euler ran a model without group structure";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lie-euler needs a group model"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)kernel_scheme(Flat{}, BatchScheme::rkmk), InputError);
  EXPECT_EQ(parse_batch_scheme("lie-heun"), BatchScheme::rkmk);
}

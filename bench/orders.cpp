// Convergence-order study with confidence intervals.
//
//   orders [--quick] [--out FILE] [--seed N]
//
// Strong orders: Monte Carlo over M paths, every path refined by the
// Brownian bridge over 5 dyadic levels (the same path at every level), the
// error at T against the pathwise exact solution (GBM, linear SDE with
// commuting matrices) or against a fine reference on the same path (+4 to
// +6 levels).  The order is minus the least-squares slope of log2 RMS error
// against level; a 99.9 % confidence interval comes from a paired bootstrap
// over paths (all levels of a path resampled together).
//
// Weak orders: exact expectations of the scheme, no sampling.  On linear SDEs
// dX = A X dt + Σ B_j X dW_j every scheme is a random linear map
// X_{n+1} = M(ξ_n) X_n, M a polynomial in the Gaussian increments (or a
// function of discrete ones), so E X_n = (E M)^n x0 and
// E[X_n ⊗ X_n] = (E[M ⊗ M])^n (x0 ⊗ x0), with E M by Gauss–Hermite
// quadrature exact for polynomials (or by enumerating three-point and
// two-point increments for weak2); on SO(3), E R_n = R0 (E M)^n with
// M = exp(σ Σ Ê_i ΔW^i) by 24-node Gauss–Hermite per axis.  Exact targets
// e^{A T} x0 and exp(T(A⊕A + Σ B_j⊗B_j)) (x0⊗x0) (Itô form), R0 e^{−σ²T}.
// The weak "interval" is the range of the local slopes over the last three
// level pairs (pre-asymptotic spread; no sampling error).
//
// Pass rule: the interval, widened by the pre-asymptotic allowance 0.15, must
// contain the declared order, and its lower end must exceed declared − 0.5.
// Every rule also caps the interval's width at 0.3: a wider interval would
// contain both an order and that order ± 0.5 once widened by the allowance
// (0.3 + 2 × 0.15 = 0.6 > 0.5), so it could not tell neighbouring orders
// apart and shows nothing.  Quick mode uses 1000 paths for this reason: at
// 300 paths the GBM intervals of euler-maruyama and srk15 were 0.36 and 0.43
// wide (both rows would now fail); the bootstrap width scales as 1/√M, and
// at 1000 paths they are 0.21 and 0.21, the widest of all rows (default seed of
// the quick study; the full study's 3000 paths give ≈ 0.12).
// Negative controls: Milstein on non-commutative noise (via the explicit
// override) must show ½ and exclude 1; Euler–Heun fed an Itô drift
// unconverted converges to the wrong limit: weak error slope ≈ 0.
//
// False-failure rate: only the 19 Monte Carlo (strong) pairs (10 of the
// type-erased schemes, 9 of the batch kernels) can fail by chance; each
// 99.9 % interval misses the true slope with probability ≤ 0.1 %, so by the
// union bound P(any false failure) ≤ 19 × 0.1 % = 1.9 %
// (conservative: a false failure also needs the miss to exceed the 0.15
// allowance).  Weak pairs are deterministic.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <unsupported/Eigen/KroneckerProduct>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "nhdiff/stochastic/batch_kernel_scheme.hpp"
#include "nhdiff/stochastic/convergence.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/group_model.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {

constexpr double kAllowance = 0.15;
constexpr double kMaxWidth = 0.3;  // an interval wider than this shows nothing (see the pass rule)
constexpr int kLevels = 5;

struct Row {
  std::string scheme, noise, problem, kind;
  double declared = 0, measured = 0, lo = 0, hi = 0;
  std::string rule;  // "order", "half-not-one", "zero"
  bool pass = false;
  std::string note;
};

double slope_of(const std::vector<double>& log2e) { return order_from_log2_errors(log2e); }

void judge(Row& r) {
  // NaN-safe: a NaN end makes the width comparison false, and the row fails.
  const bool narrow = r.hi - r.lo <= kMaxWidth;
  if (r.rule == "order") {
    r.pass = r.lo - kAllowance <= r.declared && r.declared <= r.hi + kAllowance &&
             r.lo > r.declared - 0.5;
  } else if (r.rule == "half-not-one") {
    r.pass = r.lo - kAllowance <= 0.5 && 0.5 <= r.hi + kAllowance && r.hi < 1.0;
  } else if (r.rule == "zero") {
    r.pass = r.lo - kAllowance <= 0.0 && 0.0 <= r.hi + kAllowance;
  }
  if (!narrow) {
    r.pass = false;
    r.note += (r.note.empty() ? "" : "; ") + std::string("interval wider than 0.3: shows nothing");
  }
}

// ---------------- linear test systems (Itô) ----------------------------------
struct LinDrift {
  MatX A;
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    return A.cast<S>() * x;
  }
};
struct LinNoise {
  std::vector<MatX> B;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    Mat<S> out(x.size(), static_cast<int>(B.size()));
    for (std::size_t j = 0; j < B.size(); ++j) out.col(j) = B[j].cast<S>() * x;
    return out;
  }
};
Sde<LinDrift, LinNoise> linear(const MatX& A, const std::vector<MatX>& B, NoiseClass nc) {
  return Sde<LinDrift, LinNoise>{static_cast<int>(A.rows()),
                                 static_cast<int>(B.size()),
                                 nc,
                                 Calculus::ito,
                                 LinDrift{A},
                                 LinNoise{B},
                                 {},
                                 {}};
}

// additive scalar nonlinear: dX = −sin(X) dt + σ dW (Itô = Stratonovich)
struct SinDrift {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    using std::sin;
    Vec<S> v(1);
    v(0) = -sin(x(0)) + 0.5;
    return v;
  }
};
struct ConstNoise {
  double s;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>&) const {
    Mat<S> B(1, 1);
    B(0, 0) = S(s);
    return B;
  }
};
// general-noise trigonometric system (Stratonovich)
struct TrigDrift {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    using std::cos;
    using std::sin;
    Vec<S> v(2);
    v(0) = sin(x(1)) - 0.3 * x(0);
    v(1) = cos(x(0)) - 0.3 * x(1);
    return v;
  }
};
struct TrigNoise {
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    using std::cos;
    using std::sin;
    Mat<S> B(2, 2);
    // strongly non-commuting fields (|[X1, X2]| = O(1)) so that the Lévy-area
    // error, which limits every scheme here to order ½, dominates early
    B(0, 0) = 1.2 * cos(x(1));
    B(1, 0) = S(0.8);
    B(0, 1) = 1.0 * sin(x(0)) + 0.4;
    B(1, 1) = 1.0 * cos(x(0));
    return B;
  }
};

// ---------------- the same problems as models, for the batch engine's kernels ----
// (model.hpp; runtime dimensions for the linear family).  The kernel rows run
// kernel_scheme(model, s): the very code of the batch engine at S = double.
template <NoiseClass NC>
struct LinModel {
  static constexpr bool batch_flatten = false;
  static constexpr int dim = Eigen::Dynamic;
  static constexpr int noise_dim = Eigen::Dynamic;
  static constexpr NoiseClass noise_class = NC;
  static constexpr Calculus calculus = Calculus::ito;
  MatX A;
  std::vector<MatX> B;
  int runtime_dim() const { return static_cast<int>(A.rows()); }
  int runtime_noise_dim() const { return static_cast<int>(B.size()); }
  template <class S, class T>
  Vec<S> drift(const T&, const Vec<S>& x) const {
    Vec<S> v = new_state<S>(*this);
    for (int i = 0; i < A.rows(); ++i) {
      S a = S(0.0);
      for (int c = 0; c < A.cols(); ++c) a += A(i, c) * x(c);
      v(i) = a;
    }
    return v;
  }
  template <class S, class T>
  Mat<S> noise(const T&, const Vec<S>& x) const {
    Mat<S> out = new_noise<S>(*this);
    for (std::size_t j = 0; j < B.size(); ++j)
      for (int i = 0; i < B[j].rows(); ++i) {
        S a = S(0.0);
        for (int c = 0; c < B[j].cols(); ++c) a += B[j](i, c) * x(c);
        out(i, static_cast<int>(j)) = a;
      }
    return out;
  }
};
struct SinModel {  // dX = (0.5 − sin X) dt + 0.8 dW
  static constexpr bool batch_flatten = false;
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T& t, const Eigen::Matrix<S, 1, 1>& x) const {
    return SinDrift{}(S(t), Vec<S>(x));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(0.8));
  }
};
struct TrigModel {
  static constexpr bool batch_flatten = false;
  static constexpr int dim = 2;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::stratonovich;
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> drift(const T& t, const Eigen::Matrix<S, 2, 1>& x) const {
    return TrigDrift{}(S(t), Vec<S>(x));
  }
  template <class S, class T>
  Eigen::Matrix<S, 2, 2> noise(const T& t, const Eigen::Matrix<S, 2, 1>& x) const {
    return TrigNoise{}(S(t), Vec<S>(x));
  }
};
// SO(3) isotropic BM as a group model (group_model.hpp).
struct So3Model : LeftInvariantModel<So3Model, 3, 3, GroupKind::so3> {
  static constexpr bool batch_flatten = false;
  double sigma = 0.8;
  template <class S, class T>
  GroupMatrix<S, 3> drift_algebra(const T&, const GroupMatrix<S, 3>&) const {
    return GroupMatrix<S, 3>::Constant(S(0.0));
  }
  template <class S, class T>
  GroupMatrix<S, 3> noise_algebra(const T&, const GroupMatrix<S, 3>&, int j) const {
    const S z(0.0), o(sigma);
    return j == 0   ? GroupMatrix<S, 3>(hat(o, z, z))
           : j == 1 ? GroupMatrix<S, 3>(hat(z, o, z))
                    : GroupMatrix<S, 3>(hat(z, z, o));
  }
};

// ---------------- strong study -------------------------------------------------
struct StrongCase {
  std::string problem, noise;
  System sys;
  VecX x0;
  double T;
  int base_steps;
  // exact(path) or reference(level) on the same path
  std::function<VecX(const BrownianPath&)> exact;
  int ref_extra = 0;  // > 0: reference by ref_scheme at level 4 + ref_extra
  std::string ref_scheme;
};

Row strong_row_of(const StrongCase& c, const Scheme& sch_ref, double declared,
                  const std::string& rule, int M, int B, std::uint64_t seed, bool override) {
  // The estimator is the library's (stochastic/convergence.hpp), so a user
  // measuring an order with strong_order() gets the numbers of this table.
  const Scheme* sch = &sch_ref;
  StrongOrderOptions o;
  o.paths = M;
  o.bootstrap = B;
  o.seed = seed;
  o.base_steps = c.base_steps;
  o.levels = kLevels;
  o.t0 = 0.0;
  o.t_end = c.T;
  o.confidence = 0.999;
  o.scheme_options.override_noise_class = override;
  OrderEstimate e =
      c.ref_extra > 0 ? strong_order(c.sys, *sch, c.x0, *make_scheme(c.ref_scheme), c.ref_extra, o)
                      : strong_order(c.sys, *sch, c.x0, c.exact, o);
  Row r;
  r.scheme = sch->name();
  r.noise = c.noise;
  r.problem = c.problem;
  r.kind = "strong";
  r.declared = declared;
  r.rule = rule;
  r.measured = e.order;
  r.lo = e.lo;
  r.hi = e.hi;
  r.note = e.note;
  judge(r);
  return r;
}
Row strong_row(const StrongCase& c, const std::string& scheme_name, double declared,
               const std::string& rule, int M, int B, std::uint64_t seed, bool override) {
  return strong_row_of(c, *make_scheme(scheme_name), declared, rule, M, B, seed, override);
}
/// The batch engine's kernel of scheme s on model m (kernel_scheme).
template <class Model>
Row strong_kernel_row(const StrongCase& c, const Model& m, BatchScheme s, double declared, int M,
                      int B, std::uint64_t seed) {
  return strong_row_of(c, *kernel_scheme(m, s), declared, "order", M, B, seed, false);
}

// ---------------- weak study (exact expectations of the scheme) ----------------
// E[M] and E[M⊗M] of one step of a linear system: linear_step_moments
// (stochastic/convergence.hpp), 6 Gauss–Hermite nodes (exact for
// polynomials of degree ≤ 11) or enumeration (weak2).

Row weak_linear_row(const std::string& problem, const std::string& noise, const MatX& A,
                    const std::vector<MatX>& B, NoiseClass nc, const VecX& x0, double T,
                    const std::string& scheme_name, double declared, const std::string& rule,
                    bool raw, int base_steps, std::unique_ptr<Scheme> given = nullptr) {
  auto sde = linear(A, B, nc);
  System sys = erase(sde, problem);
  auto sch = given ? std::move(given) : make_scheme(scheme_name);
  SchemeOptions opt;
  opt.raw_drift = raw;
  sch->check(sys, opt);
  const int d = sys.dim;
  VecX m1 = (A * T).exp() * x0;
  MatX G = Eigen::kroneckerProduct(A, MatX::Identity(d, d)).eval() +
           Eigen::kroneckerProduct(MatX::Identity(d, d), A).eval();
  for (const auto& Bj : B) G += Eigen::kroneckerProduct(Bj, Bj).eval();
  VecX xx = Eigen::kroneckerProduct(x0, x0).eval();
  VecX m2 = (G * T).exp() * xx;
  std::vector<double> lg(kLevels);
  for (int l = 0; l < kLevels; ++l) {
    const int n = base_steps << l;
    const double h = T / n;
    MatX EM, EMM;
    linear_step_moments(sys, *sch, opt, h, 6, EM, EMM);
    VecX e1 = EM.pow(static_cast<double>(n)) * x0 - m1;
    VecX e2 = EMM.pow(static_cast<double>(n)) * xx - m2;
    lg[l] = std::log2(std::max(e1.cwiseAbs().maxCoeff(), e2.cwiseAbs().maxCoeff()));
  }
  Row r;
  r.scheme = sch->name() + (raw ? " (Itô drift unconverted)" : "");
  r.noise = noise;
  r.problem = problem;
  r.kind = "weak";
  r.declared = declared;
  r.rule = rule;
  r.measured = slope_of(lg);
  r.lo = 1e300;
  r.hi = -1e300;
  for (int l = kLevels - 3; l < kLevels; ++l) {
    const double s = lg[l - 1] - lg[l];
    r.lo = std::min(r.lo, s);
    r.hi = std::max(r.hi, s);
  }
  r.lo = std::min(r.lo, r.measured);
  r.hi = std::max(r.hi, r.measured);
  std::ostringstream os;
  os << "exact moments E X, E X⊗X of the scheme, " << base_steps << ".."
     << (base_steps << (kLevels - 1)) << " steps, final error " << std::exp2(lg.back());
  r.note = os.str();
  judge(r);
  return r;
}

// SO(3) isotropic Brownian motion: E R_T = R0 e^{−σ²T}.
struct So3Drift {
  template <class S>
  Mat<S> operator()(const S&, const Mat<S>&) const {
    return Mat<S>::Zero(3, 3);
  }
};
struct So3Noise {
  double sigma;
  template <class S>
  std::vector<Mat<S>> operator()(const S&, const Mat<S>&) const {
    const S z(0.0), o(sigma);
    return {hat(o, z, z), hat(z, o, z), hat(z, z, o)};
  }
};

Row weak_so3_row(const std::string& scheme_name, double sigma, double T, int base_steps,
                 std::unique_ptr<Scheme> given = nullptr) {
  LieSde<So3Drift, So3Noise> l;
  l.N = 3;
  l.noise_dim = 3;
  l.noise_class = NoiseClass::general;
  l.noise = So3Noise{sigma};
  System sys = erase_lie(l, "so3");
  auto sch = given ? std::move(given) : make_scheme(scheme_name);
  if (!given) sch->check(sys);
  std::vector<double> gx, gw;
  gauss_hermite(24, gx, gw);
  std::vector<double> lg(kLevels);
  for (int lev = 0; lev < kLevels; ++lev) {
    const int n = base_steps << lev;
    const double h = T / n, sh = std::sqrt(h);
    MatX EM = MatX::Zero(3, 3);
    Workspace ws;
    Increment inc;
    inc.resize(3, false, false);
    for (int a = 0; a < 24; ++a)
      for (int b = 0; b < 24; ++b)
        for (int c = 0; c < 24; ++c) {
          inc.dW << sh * gx[a], sh * gx[b], sh * gx[c];
          VecX x = Eigen::Map<const VecX>(MatX::Identity(3, 3).eval().data(), 9);
          sch->step(sys, {}, 0.0, h, inc, x, ws);
          EM += gw[a] * gw[b] * gw[c] * Eigen::Map<const MatX>(x.data(), 3, 3);
        }
    // the embedding Euler–Maruyama step is affine in x: E[x_{n+1}] = E[M] applied linearly
    MatX ER = EM.pow(static_cast<double>(n));
    lg[lev] =
        std::log2((ER - std::exp(-sigma * sigma * T) * MatX::Identity(3, 3)).cwiseAbs().maxCoeff());
  }
  Row r;
  r.scheme = sch->name();
  r.noise = "general";
  r.problem = "SO(3) isotropic BM, E R_T = e^{-σ²T}";
  r.kind = "weak";
  r.declared = 1.0;
  r.rule = "order";
  r.measured = slope_of(lg);
  r.lo = r.hi = r.measured;
  for (int k = kLevels - 3; k < kLevels; ++k) {
    r.lo = std::min(r.lo, lg[k - 1] - lg[k]);
    r.hi = std::max(r.hi, lg[k - 1] - lg[k]);
  }
  r.note = "exact E R of the scheme (24³-node Gauss–Hermite), " + std::to_string(base_steps) +
           ".." + std::to_string(base_steps << (kLevels - 1)) + " steps";
  judge(r);
  return r;
}

MatX rot(double a, double w) {  // a I + w J
  MatX m(2, 2);
  m << a, -w, w, a;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out;
  std::uint64_t seed = 20260101;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--seed" && i + 1 < argc)
      seed = std::stoull(argv[++i]);
    else {
      std::cerr << "orders: unknown argument '" << a << "' (use --quick, --out FILE, --seed N)\n";
      return 2;
    }
  }
  const int M = quick ? 1000 : 3000;  // quick: narrow enough for the 0.3 width cap (pass rule)
  const int B = quick ? 4000 : 10000;
  std::vector<Row> rows;

  // --- strong, exact solutions ---
  {
    const double mu = 0.6, sg = 0.7, T = 1.0;
    StrongCase c;
    c.problem = "GBM dX = 0.6X dt + 0.7X dW (exact)";
    c.noise = "scalar";
    c.sys = erase(linear(MatX::Constant(1, 1, mu), {MatX::Constant(1, 1, sg)}, NoiseClass::scalar),
                  "gbm");
    c.x0 = VecX::Constant(1, 1.0);
    c.T = T;
    c.base_steps = 4;
    c.exact = [=](const BrownianPath& p) {
      return VecX::Constant(1, std::exp((mu - 0.5 * sg * sg) * T + sg * p.total(0)(0)));
    };
    rows.push_back(strong_row(c, "euler-maruyama", 0.5, "order", M, B, seed + 1, false));
    rows.push_back(strong_row(c, "milstein", 1.0, "order", M, B, seed + 2, false));
    rows.push_back(strong_row(c, "euler-heun", 1.0, "order", M, B, seed + 3, false));
    rows.push_back(strong_row(c, "srk15", 1.5, "order", M, B, seed + 4, false));
    // The batch kernels.  A kernel that is the same method as a type-erased
    // scheme (euler-maruyama, milstein, euler-heun) runs on that row's
    // Brownian paths (same seed): on identical paths the two must give the
    // same estimate, so the pair is also a cross-check of the two engines.
    // srk15 (Rößler's SRI, another method than Platen's) has its own seed.
    const LinModel<NoiseClass::scalar> m{MatX::Constant(1, 1, mu), {MatX::Constant(1, 1, sg)}};
    rows.push_back(strong_kernel_row(c, m, BatchScheme::euler_maruyama, 0.5, M, B, seed + 1));
    rows.push_back(strong_kernel_row(c, m, BatchScheme::milstein, 1.0, M, B, seed + 2));
    rows.push_back(strong_kernel_row(c, m, BatchScheme::euler_heun, 1.0, M, B, seed + 3));
    rows.push_back(strong_kernel_row(c, m, BatchScheme::srk15, 1.5, M, B, seed + 104));
  }
  {
    // commuting 2×2: A = aI + wJ, B1 = b1 I + c1 J, B2 = b2 I → exact
    // X_T = exp((A − ½ΣB_j²)T + ΣB_j W_j) x0.
    const MatX A = rot(-0.2, 0.8), B1 = rot(0.3, 0.4), B2 = rot(0.5, 0.0);
    StrongCase c;
    c.problem = "linear 2D, commuting A, B1, B2 (exact)";
    c.noise = "commutative";
    c.sys = erase(linear(A, {B1, B2}, NoiseClass::commutative), "comm");
    c.x0 = VecX(2);
    c.x0 << 1.0, 0.5;
    c.T = 1.0;
    c.base_steps = 4;
    const VecX x0 = c.x0;
    c.exact = [=](const BrownianPath& p) {
      VecX W = p.total(0);
      MatX L = (A - 0.5 * (B1 * B1 + B2 * B2)) * 1.0 + B1 * W(0) + B2 * W(1);
      return VecX(L.exp() * x0);
    };
    rows.push_back(strong_row(c, "milstein", 1.0, "order", M, B, seed + 5, false));
    rows.push_back(strong_row(c, "euler-heun", 1.0, "order", M, B, seed + 6, false));
    const LinModel<NoiseClass::commutative> m{A, {B1, B2}};
    rows.push_back(strong_kernel_row(c, m, BatchScheme::milstein, 1.0, M, B, seed + 5));
    rows.push_back(strong_kernel_row(c, m, BatchScheme::euler_heun, 1.0, M, B, seed + 6));
  }
  {
    StrongCase c;
    c.problem = "dX = (0.5 − sin X) dt + 0.8 dW (reference)";
    c.noise = "additive";
    auto sde = make_sde(1, 1, NoiseClass::additive, Calculus::ito, SinDrift{}, ConstNoise{0.8});
    c.sys = erase(sde, "sin-additive");
    c.x0 = VecX::Constant(1, 0.3);
    c.T = 1.0;
    c.base_steps = 4;
    c.ref_extra = 4;
    c.ref_scheme = "srk15";
    rows.push_back(strong_row(c, "euler-maruyama", 1.0, "order", M, B, seed + 7, false));
    rows.push_back(strong_row(c, "srk15", 1.5, "order", M, B, seed + 8, false));
    // The SRI kernel is not listed here: on this problem its slope over
    // 4..64 steps is 1.76 [1.72, 1.81] (quick study), above its asymptotic
    // 1.5 — its order-1.5 error constant is small, so the higher-order terms
    // still dominate on these grids, and the rule (declared ± 0.15) cannot
    // hold; its 1.5 is measured on GBM above and, with exact solutions, on
    // diagonal and scalar noise in stochastic/tests/test_batch_schemes.cpp.
    rows.push_back(
        strong_kernel_row(c, SinModel{}, BatchScheme::euler_maruyama, 1.0, M, B, seed + 7));
    rows.push_back(
        strong_kernel_row(c, SinModel{}, BatchScheme::euler_implicit, 1.0, M, B, seed + 110));
  }
  {
    StrongCase c;
    c.problem = "trigonometric 2D, [X1, X2] ≠ 0 (reference)";
    c.noise = "general";
    auto sde =
        make_sde(2, 2, NoiseClass::general, Calculus::stratonovich, TrigDrift{}, TrigNoise{});
    c.sys = erase(sde, "trig-general");
    c.x0 = VecX(2);
    c.x0 << 0.2, -0.3;
    c.T = 1.0;
    c.base_steps = 4;
    c.ref_extra = quick ? 4 : 6;
    c.ref_scheme = "euler-heun";
    rows.push_back(strong_row(c, "euler-heun", 0.5, "order", M, B, seed + 9, false));
    rows.push_back(strong_kernel_row(c, TrigModel{}, BatchScheme::euler_heun, 0.5, M, B, seed + 9));
    // negative control: Milstein forced onto non-commutative noise
    Row r = strong_row(c, "milstein", 0.5, "half-not-one", M, B, seed + 10, true);
    r.scheme += " (override: negative control)";
    rows.push_back(r);
  }
  // --- weak, exact expectations of the schemes ---
  {
    MatX A = MatX::Constant(1, 1, 0.6), S = MatX::Constant(1, 1, 0.7);
    VecX x0 = VecX::Constant(1, 1.0);
    const std::string P = "GBM, E X_T and E X_T² (exact moments)";
    for (auto [n, o] : std::vector<std::pair<std::string, double>>{{"euler-maruyama", 1.0},
                                                                   {"euler-heun", 1.0},
                                                                   {"milstein", 1.0},
                                                                   {"srk15", 2.0},
                                                                   {"weak2", 2.0}})
      rows.push_back(weak_linear_row(P, "scalar", A, {S}, NoiseClass::scalar, x0, 1.0, n, o,
                                     "order", false, 8));
    const LinModel<NoiseClass::scalar> m{A, {S}};
    for (auto [k, o] :
         std::vector<std::pair<BatchScheme, double>>{{BatchScheme::euler_maruyama, 1.0},
                                                     {BatchScheme::euler_heun, 1.0},
                                                     {BatchScheme::milstein, 1.0},
                                                     {BatchScheme::weak2, 2.0},
                                                     {BatchScheme::euler_implicit, 1.0}})
      rows.push_back(weak_linear_row(P, "scalar", A, {S}, NoiseClass::scalar, x0, 1.0, "", o,
                                     "order", false, 8, kernel_scheme(m, k)));
    // The SRI kernel's weak order is 1.5 (its tableau misses the weak-2
    // conditions); over 8..128 steps its slope is still 1.76 (pre-asymptotic),
    // so it is measured on 64..1024 steps.
    rows.push_back(weak_linear_row(P, "scalar", A, {S}, NoiseClass::scalar, x0, 1.0, "", 1.5,
                                   "order", false, 64, kernel_scheme(m, BatchScheme::srk15)));
    // negative control: Euler–Heun on the Itô GBM with the drift unconverted
    rows.push_back(weak_linear_row(P, "scalar", A, {S}, NoiseClass::scalar, x0, 1.0, "euler-heun",
                                   0.0, "zero", true, 8));
  }
  {
    MatX A(2, 2), B1(2, 2), B2(2, 2);
    A << -0.3, 0.5, -0.4, -0.2;
    B1 << 0.3, 0.2, 0.0, -0.1;
    B2 << 0.0, 0.3, -0.25, 0.1;
    VecX x0(2);
    x0 << 1.0, -0.5;
    const std::string P = "linear 2D, [B1, B2] ≠ 0 (exact moments)";
    for (auto [n, o] : std::vector<std::pair<std::string, double>>{
             {"euler-maruyama", 1.0}, {"euler-heun", 1.0}, {"weak2", 2.0}})
      rows.push_back(weak_linear_row(P, "general", A, {B1, B2}, NoiseClass::general, x0, 1.0, n, o,
                                     "order", false, 8));
    const LinModel<NoiseClass::general> m{A, {B1, B2}};
    for (auto [k, o] :
         std::vector<std::pair<BatchScheme, double>>{{BatchScheme::euler_maruyama, 1.0},
                                                     {BatchScheme::euler_heun, 1.0},
                                                     {BatchScheme::weak2, 2.0},
                                                     {BatchScheme::euler_implicit, 1.0}})
      rows.push_back(weak_linear_row(P, "general", A, {B1, B2}, NoiseClass::general, x0, 1.0, "", o,
                                     "order", false, 8, kernel_scheme(m, k)));
  }
  for (const char* n : {"lie-euler", "rkmk", "euler-maruyama"})
    rows.push_back(weak_so3_row(n, 0.8, 1.0, 4));
  for (BatchScheme k : {BatchScheme::lie_euler, BatchScheme::rkmk, BatchScheme::euler_heun})
    rows.push_back(weak_so3_row("", 0.8, 1.0, 4, kernel_scheme(So3Model{}, k)));

  // --- output ---
  std::ostringstream md;
  md << "# Measured convergence orders\n\n"
     << "Generated by `bench/orders" << (quick ? " --quick" : "") << "` (seed " << seed
     << "); do not edit.  Strong: 99.9 % paired-bootstrap interval of the fitted slope of log2 RMS "
        "error over 5 dyadic levels on the same Brownian paths.  Weak: exact expectations of the "
        "scheme (no sampling); the interval is the range of the last local slopes.  Pass: "
        "interval ± 0.15 (pre-asymptotic allowance) contains the declared order and its lower end "
        "exceeds declared − 0.5; negative controls as marked; every interval must be at most 0.3 "
        "wide "
        "(a wider one cannot separate neighbouring orders).  Expected false-failure rate over "
        "all pairs ≤ 1.9 % (19 Monte Carlo pairs × 0.1 %; weak pairs deterministic).  Rows named "
        "\"(batch kernel)\" run the batch engine's kernels at S = double (kernel_scheme): its "
        "srk15 is "
        "Rößler's SRI (weak 1.5), its weak2 Platen's explicit scheme; the other rows are the "
        "type-erased schemes.\n\n"
     << "| scheme | noise class | problem | kind | declared | measured | interval | pass | notes "
        "|\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  int failed = 0;
  char buf[512];
  for (const Row& r : rows) {
    std::string decl = r.rule == "order"  ? std::to_string(r.declared).substr(0, 4)
                       : r.rule == "zero" ? "wrong limit (slope 0)"
                                          : "½ (must exclude 1)";
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %s | %.3f | [%.3f, %.3f] | %s | %s |\n",
                  r.scheme.c_str(), r.noise.c_str(), r.problem.c_str(), r.kind.c_str(),
                  decl.c_str(), r.measured, r.lo, r.hi, r.pass ? "yes" : "**NO**", r.note.c_str());
    md << buf;
    if (!r.pass) ++failed;
  }
  md << "\n" << (failed ? std::to_string(failed) + " pair(s) FAILED\n" : "all pairs pass\n");

  // --- staying on the group: ‖RᵀR − I‖_F after many steps ---
  {
    LieSde<So3Drift, So3Noise> l;
    l.N = 3;
    l.noise_dim = 3;
    l.noise_class = NoiseClass::general;
    l.noise = So3Noise{0.8};
    System sys = erase_lie(l, "so3");
    const int steps = quick ? 100000 : 1000000;
    const double h = 1e-3;
    md << "\n## Staying on SO(3)\n\n‖RᵀR − I‖_F after " << steps
       << " steps (h = 1e-3, σ = 0.8, one path, seed " << seed << "); bound 1e-11 at 10⁶ steps.\n\n"
       << "| scheme | steps | defect |\n|---|---|---|\n";
    Philox rng(seed);
    for (const char* name : {"lie-euler", "rkmk", "euler-maruyama"}) {
      auto sch = make_scheme(name);
      VecX x = Eigen::Map<const VecX>(MatX::Identity(3, 3).eval().data(), 9);
      Workspace ws;
      Increment inc;
      const int n = std::string(name) == "euler-maruyama" ? 1000 : steps;
      for (int s = 0; s < n; ++s) {
        draw_increment(rng, RandomKind::gaussian, 0, s, h, 3, inc);
        sch->step(sys, {}, s * h, h, inc, x, ws);
      }
      const double def = orthogonality_defect(Eigen::Map<const MatX>(x.data(), 3, 3));
      std::snprintf(buf, sizeof buf, "| %s%s | %d | %.3e |\n", name,
                    std::string(name) == "euler-maruyama" ? " (embedding, negative control)" : "",
                    n, def);
      md << buf;
      if (std::string(name) != "euler-maruyama" && !(def <= 1e-11)) {
        md << "**defect above 1e-11**\n";
        ++failed;
      }
    }
  }
  std::cout << md.str();
  if (!out.empty()) {
    std::ofstream f(out);
    if (!f) {
      std::cerr << "orders: cannot write " << out << "\n";
      return 2;
    }
    f << md.str();
  }
  return failed ? 1 : 0;
}

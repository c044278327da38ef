// The system concepts (concepts.hpp): every built-in description models
// them for the scalars the library instantiates, types that lack a member do
// not, and a Chaplygin description read through AsNonholonomic gives the
// non-holonomic machinery the same D.
#include <gtest/gtest.h>

#include <type_traits>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/mechanics/chaplygin.hpp"
#include "nhdiff/mechanics/concepts.hpp"
#include "nhdiff/mechanics/nonholonomic.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {
using D1 = ad::Dual<double>;
using D2 = ad::Dual<ad::Dual<double>>;

template <class Sys>
constexpr bool chaplygin_for_all_scalars =
    ChaplyginSystem<Sys, double>&& ChaplyginSystem<Sys, D1>&& ChaplyginSystem<Sys, D2>;

static_assert(chaplygin_for_all_scalars<NonholonomicParticleSystem>);
static_assert(chaplygin_for_all_scalars<RobotSystem>);
static_assert(chaplygin_for_all_scalars<RollingDiskSystem>);
static_assert(chaplygin_for_all_scalars<ChaplyginBallSystem>);
static_assert(chaplygin_for_all_scalars<RandomChaplyginSystem>);
static_assert(NonholonomicSystem<NonholonomicParticleSystem>);
// The snakeboard's symmetry SE(2) is not Chaplygin (D ∩ V ≠ 0).
static_assert(NonholonomicSymmetricSystem<SnakeboardSystem, double>);
static_assert(NonholonomicSymmetricSystem<SnakeboardSystem, D2>);
static_assert(!ChaplyginSystem<SnakeboardSystem>);
static_assert(NonholonomicSystem<AsNonholonomic<RobotSystem>, D1>);
static_assert(detail::HasConstraintForms<AsNonholonomic<RobotSystem>, double>);
static_assert(std::is_same_v<ChaplyginAsNH<RobotSystem>, AsNonholonomic<RobotSystem>>);

// Negative examples: what the concepts reject.
struct MetricOnly {
  int dim_q() const { return 2; }
  template <class S>
  Mat<S> metric(const Vec<S>&) const {
    return Mat<S>::Identity(2, 2);
  }
};
struct NoGenerators : MetricOnly {
  int dim_base() const { return 1; }
  int dim_group() const { return 1; }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    Mat<S> A(1, 2);
    A << S(0.0) * q(0), S(1.0);
    return A;
  }
};
struct WithGenerators : NoGenerators {
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z(2, 1);
    Z << S(0.0), S(1.0);
    return Z;
  }
};
static_assert(!NonholonomicSystem<MetricOnly>);
static_assert(!ChaplyginSystem<NoGenerators>);
static_assert(!NonholonomicSystem<NoGenerators>);
static_assert(ChaplyginSystem<WithGenerators>);
static_assert(!NonholonomicSymmetricSystem<WithGenerators>);
}  // namespace

TEST(Concepts, AsNonholonomicProjectsOntoTheHorizontalLifts) {
  // D = ker A = image of hl: the μ-orthogonal projection Π of the
  // non-holonomic machinery must fix every hl(X) and move every v by a
  // μ-orthogonal complement of D.  Kills: rank() = dim_group() (Π onto the
  // wrong-dimensional space) or constraint_forms = generators.
  RobotParams p;
  p.l = 0.3;
  RobotSystem sys{p};
  AsNonholonomic<RobotSystem> nh{sys};
  VecX q(5);
  q << 0.3, -0.7, 1.1, 0.2, 0.9;
  const MatX Pi = nh_projection<double>(nh, q);
  const MatX H = horizontal_lift_matrix<double>(sys, q);
  const MatX mu = sys.metric<double>(q);
  EXPECT_LT((Pi * H - H).norm(), 1e-12);
  VecX v(5);
  v << 1.0, -2.0, 0.5, 0.3, -0.4;
  const VecX perp = v - Pi * v;
  EXPECT_LT((H.transpose() * mu * perp).norm(), 1e-12);
  EXPECT_GT(perp.norm(), 1e-3);  // v was not in D: the check has something to see
  EXPECT_NEAR((Pi * Pi - Pi).norm(), 0.0, 1e-12);
}

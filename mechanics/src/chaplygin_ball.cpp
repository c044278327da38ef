// Chaplygin's ball: instantiation of the Chaplygin machinery and the SO(3)
// atlas (systems/chaplygin_ball.hpp).
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"

#include "nhdiff/mechanics/chaplygin_model.hpp"

namespace nhdiff::mechanics {

void validate(const ChaplyginBallParams& p) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "chaplygin_ball: parameter " << name << " = " << v
         << " must be positive (the metric is singular otherwise)";
      throw InputError(os.str());
    }
  };
  pos(p.m, "m");
  pos(p.r, "r");
  pos(p.I1, "I1");
  pos(p.I2, "I2");
  pos(p.I3, "I3");
}

std::unique_ptr<ChaplyginModel> make_chaplygin_ball_model(const ChaplyginBallParams& p,
                                                          const Eigen::Quaterniond& centre) {
  validate(p);
  return make_chaplygin_model(ChaplyginBallSystem{p, centre.normalized()});
}

Eigen::Vector3d gibbs_coordinates(const Eigen::Quaterniond& c, const Eigen::Quaterniond& q) {
  Eigen::Quaterniond p = c.conjugate() * q.normalized();
  if (p.w() < 0) p.coeffs() *= -1.0;
  if (p.w() < 1e-8)
    throw DomainError("gibbs_coordinates: rotation by pi relative to the chart centre");
  return 2.0 * p.vec() / p.w();
}

Eigen::Quaterniond atlas_centre(const Eigen::Quaterniond& q) {
  const double s = std::sqrt(0.5);
  std::vector<Eigen::Quaterniond> cs = {Eigen::Quaterniond::Identity()};
  for (int i = 0; i < 3; ++i)
    for (double sg : {1.0, -1.0}) {
      Eigen::Quaterniond c(s, 0, 0, 0);
      c.vec()(i) = sg * s;
      cs.push_back(c);
    }
  Eigen::Quaterniond best = cs[0];
  double bd = -1.0;
  for (const auto& c : cs) {
    const double d = std::abs(c.dot(q.normalized()));
    if (d > bd + 1e-12) {
      bd = d;
      best = c;
    }
  }
  return best;
}

double ball_potential(const ChaplyginBallParams& p, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond c = atlas_centre(q);
  auto m_id = make_chaplygin_ball_model(p, id);
  const VecX zero = VecX::Zero(3);
  double F = 0.0;
  if (c.vec().norm() > 0) F += m_id->potential(VecX(gibbs_coordinates(id, c)), zero);
  auto m_c = make_chaplygin_ball_model(p, c);
  F += m_c->potential(VecX(gibbs_coordinates(c, q)), zero);
  return F;
}

}  // namespace nhdiff::mechanics

#pragma once
// Coordinate charts and atlases.
//
// A Chart is an open subset of R^n described by a domain test, with optional
// periodic coordinates (angles: period > 0) and coordinate names.  An Atlas
// is a list of charts with transition maps φ_ij (coordinates in chart j of a
// point given in chart i), a generic functor so that tangent vectors are
// pushed forward by the AD Jacobian of φ_ij, and a rule that says when a
// point should leave its chart (e.g. the stereographic coordinate grows
// beyond a threshold).  Following a curve through the atlas switches charts
// when that rule fires (`Atlas::normalize`).
//
// The round S² is provided as two stereographic charts (`sphere_atlas`):
// chart 0 projects from the north pole, chart 1 from the south pole, with
// transition u ↦ u/|u|² both ways; a point leaves its chart when |u| > the
// threshold (default 1.5, so that after a switch |u| < 1/1.5: hysteresis).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::geometry {

struct Chart {
  std::string name;
  int dim = 0;
  std::vector<std::string> coord_names;     ///< one per coordinate (may be empty)
  std::vector<double> period;               ///< per coordinate: 0 = not periodic
  std::function<bool(const VecX&)> domain;  ///< empty = all of R^n

  bool contains(const VecX& q) const {
    if (q.size() != dim) return false;
    if (!q.allFinite()) return false;
    return !domain || domain(q);
  }
  bool is_periodic(int i) const { return i < static_cast<int>(period.size()) && period[i] > 0; }
  /// Reduce the periodic coordinates into [−P/2, P/2).
  VecX wrap(const VecX& q) const {
    VecX out = q;
    for (int i = 0; i < q.size(); ++i)
      if (is_periodic(i)) {
        const double P = period[i];
        out(i) = q(i) - P * std::floor(q(i) / P + 0.5);
      }
    return out;
  }
  /// Difference b − a of two coordinate vectors, periodic coordinates taken
  /// to the nearest representative.
  VecX difference(const VecX& a, const VecX& b) const {
    VecX d = b - a;
    for (int i = 0; i < d.size(); ++i)
      if (is_periodic(i)) d(i) -= period[i] * std::floor(d(i) / period[i] + 0.5);
    return d;
  }
  /// Throw an InputError naming the point unless q lies in the chart.
  void require(const VecX& q, const std::string& what) const {
    if (!contains(q))
      throw InputError(what + ": point " + format_point(q) + " is outside chart '" + name + "'");
  }
};

/// A chart covering R^n, with the listed coordinates periodic.
inline Chart euclidean_chart(int n, const std::vector<double>& periods = {},
                             const std::vector<std::string>& names = {},
                             const std::string& name = "R^n") {
  Chart c;
  c.name = name;
  c.dim = n;
  c.period = periods;
  c.coord_names = names;
  return c;
}

/// A point of an atlas: chart index and coordinates in that chart.
struct AtlasPoint {
  int chart = 0;
  VecX q;
};

/// An atlas with transition functor T providing
///   template <class S> Vec<S> operator()(int i, int j, const Vec<S>& q) const;
///   bool should_leave(int i, const VecX& q) const;
template <class T>
struct Atlas {
  std::vector<Chart> charts;
  T transition;

  int size() const { return static_cast<int>(charts.size()); }

  /// Coordinates in chart j of the point (i, q).
  VecX map(int i, int j, const VecX& q) const { return i == j ? q : VecX(transition(i, j, q)); }
  /// Jacobian of the transition φ_ij at q (by AD).
  MatX jacobian(int i, int j, const VecX& q) const {
    if (i == j) return MatX::Identity(q.size(), q.size());
    return ad::jacobian([&](const auto& p) { return transition(i, j, p); }, q);
  }
  /// Push a tangent vector v at (i, q) into chart j.
  VecX push_vector(int i, int j, const VecX& q, const VecX& v) const {
    return jacobian(i, j, q) * v;
  }
  bool needs_switch(const AtlasPoint& p) const {
    return !charts[p.chart].contains(p.q) || transition.should_leave(p.chart, p.q);
  }
  /// If the point should leave its chart, move it (and the tangent vectors
  /// in the columns of V, if any) to the first chart where it need not
  /// leave.  Returns true if the chart changed.
  bool normalize(AtlasPoint& p, MatX* V = nullptr) const {
    if (!needs_switch(p)) return false;
    for (int j = 0; j < size(); ++j) {
      if (j == p.chart) continue;
      VecX qj = map(p.chart, j, p.q);
      AtlasPoint cand{j, qj};
      if (charts[j].contains(qj) && !transition.should_leave(j, qj)) {
        if (V) *V = jacobian(p.chart, j, p.q) * (*V);
        p = cand;
        return true;
      }
    }
    throw DomainError("Atlas::normalize: no chart accepts the point " + format_point(p.q) +
                      " of chart '" + charts[p.chart].name + "'");
  }
};

/// Transitions of the two stereographic charts of S²: u ↦ u/|u|².
struct StereographicTransition {
  double threshold = 1.5;
  template <class S>
  Vec<S> operator()(int /*i*/, int /*j*/, const Vec<S>& u) const {
    S r2 = u(0) * u(0) + u(1) * u(1);
    Vec<S> out(2);
    out(0) = u(0) / r2;
    out(1) = u(1) / r2;
    return out;
  }
  bool should_leave(int /*i*/, const VecX& u) const { return u.norm() > threshold; }
};

/// S² as two stereographic charts: 0 from the north pole (metric
/// SphereStereographic{+1}), 1 from the south pole (SphereStereographic{−1}).
inline Atlas<StereographicTransition> sphere_atlas(double threshold = 1.5) {
  if (!(threshold > 1.0)) throw InputError("sphere_atlas: threshold must be > 1");
  Atlas<StereographicTransition> a;
  for (int k = 0; k < 2; ++k) {
    Chart c;
    c.name = k == 0 ? "stereographic from N" : "stereographic from S";
    c.dim = 2;
    c.coord_names = {"u1", "u2"};
    c.domain = [](const VecX& u) { return u.allFinite(); };
    a.charts.push_back(c);
  }
  a.transition.threshold = threshold;
  return a;
}

}  // namespace nhdiff::geometry

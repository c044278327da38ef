// nhdiff systems / drift / measure — owned by the mechanics layer.
// Contract (DESIGN.md): `systems [--json]`,
// `drift SYSTEM [--param k=v ...] [--at coord=v ...] [--json]`,
// `measure SYSTEM [--param k=v ...] [--at coord=v ...] [--json]`.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::cli {
namespace {

using mechanics::ParamMap;
using mechanics::SystemInfo;

struct SystemArgs {
  std::string system;
  std::vector<std::string> params;
  std::vector<std::string> at;
  bool json = false;
};

nlohmann::json params_json(const SystemInfo& info, const ParamMap& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& sp : info.params) j[sp.name] = p.at(sp.name);
  return j;
}

nlohmann::json point_json(const SystemInfo& info, const ParamMap& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& c : info.at_coords) j[c] = p.at(c);
  return j;
}

nlohmann::json num_or_null(double x) {
  if (std::isfinite(x)) return x;
  return nullptr;
}

/// The default point: all base coordinates 0 (identity quaternion on a
/// group base).
ParamMap default_point(const SystemInfo& info) {
  ParamMap p;
  for (const auto& c : info.at_coords) p[c] = 0.0;
  if (info.at_coords.size() == 4 && info.at_coords[0] == "w") p["w"] = 1.0;
  return p;
}

int run_systems(bool json) {
  const auto& reg = registry();
  if (json) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& s : reg.all()) {
      nlohmann::json params = nlohmann::json::array();
      for (const auto& p : s.params)
        params.push_back(
            {{"name", p.name}, {"default", p.default_value}, {"description", p.description}});
      nlohmann::json plan_params = nlohmann::json::array();  // parameters of `plan` only
      for (const auto& p : s.plan_params)
        plan_params.push_back(
            {{"name", p.name}, {"default", p.default_value}, {"description", p.description}});
      arr.push_back({{"name", s.name},
                     {"description", s.description},
                     {"params", params},
                     {"coords", s.coords},
                     {"base", s.base},
                     {"base_coords", s.base_coords},
                     {"at_coords", s.at_coords},
                     {"group", s.group},
                     {"drift", static_cast<bool>(s.drift)},
                     {"measure", static_cast<bool>(s.measure)},
                     {"capabilities", mechanics::capabilities(s)},
                     {"plan_params", plan_params}});
    }
    std::cout << nlohmann::json{{"systems", arr}}.dump(2) << "\n";
    return 0;
  }
  for (const auto& s : reg.all()) {
    std::cout << s.name << " — " << s.description << "\n  params:";
    for (const auto& p : s.params) std::cout << " " << p.name << "=" << p.default_value;
    if (!s.plan_params.empty()) {
      std::cout << "\n  plan params:";
      for (const auto& p : s.plan_params) std::cout << " " << p.name << "=" << p.default_value;
    }
    std::cout << "\n  coords:";
    for (const auto& c : s.coords) std::cout << " " << c;
    if (!s.base.empty()) {
      std::cout << "\n  base " << s.base << ":";
      for (const auto& c : s.base_coords) std::cout << " " << c;
    }
    std::cout << "\n  capabilities:";
    for (const auto& c : mechanics::capabilities(s)) std::cout << " " << c;
    std::cout << "\n";
  }
  return 0;
}

nlohmann::json vec_json(const VecX& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(num_or_null(v(i)));
  return j;
}
nlohmann::json mat_json(const MatX& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) j.push_back(vec_json(m.row(i).transpose()));
  return j;
}

/// "psi1=0.5 psi2=1" for messages and text output (full precision).
std::string point_text(const SystemInfo& info, const ParamMap& p) {
  std::ostringstream os;
  for (const auto& c : info.at_coords)
    os << (&c == &info.at_coords.front() ? "" : " ") << c << "=" << Full{p.at(c)};
  return os.str();
}

/// The curvature pairing P_ijk = ⟨J(hl ∂_i), Curv(∂_j, ∂_k)⟩ at the base
/// point x (fibre 0; the pairing is G-invariant), with Curv(X, Y) =
/// −A([hor X, hor Y]) (CLAIMS.md) and J the momentum map: the tensor behind
/// Ξ (e:JK) and β (e:beta2: β_j = Σ_ik (μ0⁻¹)^ik P_ijk).  Empty where the
/// entry has no model in global base coordinates.
std::vector<MatX> curvature_pairing(const mechanics::ChaplyginModel* model, const SystemInfo& info,
                                    const ParamMap& at) {
  if (!model || info.at_coords != info.base_coords) return {};
  const int m = model->dim_base();
  VecX q = VecX::Zero(model->dim_q());
  for (int i = 0; i < m; ++i) q(i) = at.at(info.base_coords[static_cast<std::size_t>(i)]);
  const MatX H = model->horizontal_lift(q);            // n×m: hl ∂_i
  const std::vector<MatX> curv = model->curvature(q);  // [a](j, k)
  std::vector<MatX> P(static_cast<std::size_t>(m), MatX::Zero(m, m));
  for (int i = 0; i < m; ++i) {
    const VecX J = model->momentum(q, H.col(i));
    for (std::size_t a = 0; a < curv.size(); ++a)
      P[static_cast<std::size_t>(i)] += J(static_cast<int>(a)) * curv[a];
  }
  return P;
}

int run_drift(const SystemArgs& a) {
  const SystemInfo& info = registry().at(a.system);
  if (!info.drift) throw InputError("drift: system '" + a.system + "' has no drift computation");
  ParamMap params = mechanics::resolve_params(info, a.params);
  auto pts = mechanics::parse_at_points(info, a.at);
  if (pts.empty()) pts.push_back(default_point(info));
  // Several points: repeat the full coordinate list (a repeated coordinate
  // starts a new point).  The JSON keeps the first point's fields at the
  // top level and adds "points" with one entry per point.
  std::vector<mechanics::DriftResult> ds;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    std::string inputs = "at point " + std::to_string(k + 1) + ": " + point_text(info, pts[k]);
    if (!a.params.empty()) inputs += "; " + given_params(a.params);
    ds.push_back(
        with_inputs(inputs, param_names(a.params), [&] { return info.drift(params, pts[k]); }));
  }
  std::shared_ptr<const mechanics::ChaplyginModel> model;
  if (info.model) model = info.model(params);
  std::vector<std::vector<MatX>> pairing;
  for (std::size_t k = 0; k < pts.size(); ++k)
    pairing.push_back(curvature_pairing(model.get(), info, pts[k]));
  auto point_entry = [&](std::size_t k) {
    const mechanics::DriftResult& d = ds[k];
    nlohmann::json j;
    j["at"] = point_json(info, pts[k]);
    j["b"] = vec_json(d.b);
    j["b_from_beta"] = vec_json(d.b_from_beta);
    j["mu0"] = d.mu0.size() ? mat_json(d.mu0) : nlohmann::json(nullptr);
    j["beta"] = d.beta.size() ? vec_json(d.beta) : nlohmann::json(nullptr);
    j["beta_from_divergence"] =
        d.beta_by_divergence.size() ? vec_json(d.beta_by_divergence) : nlohmann::json(nullptr);
    if (pairing[k].empty()) {
      j["curvature_pairing"] = nullptr;
    } else {
      nlohmann::json p = nlohmann::json::array();
      for (const MatX& Pi : pairing[k]) p.push_back(mat_json(Pi));
      j["curvature_pairing"] = p;
    }
    return j;
  };
  if (a.json) {
    nlohmann::json j = point_entry(0);
    j["system"] = info.name;
    j["params"] = params_json(info, params);
    j["coords"] = ds[0].coords;
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t k = 0; k < pts.size(); ++k) all.push_back(point_entry(k));
    j["points"] = all;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const mechanics::DriftResult& d = ds[k];
    std::cout << (k ? "\n" : "") << "drift b of " << info.name << " (convention-free, e:AM) at "
              << point_text(info, pts[k]) << "\n";
    for (size_t i = 0; i < d.coords.size(); ++i)
      std::cout << "  b[" << d.coords[i] << "] = " << Full{d.b(static_cast<int>(i))}
                << "   (mu0^-1 beta: " << Full{d.b_from_beta(static_cast<int>(i))} << ")\n";
    if (d.beta.size())
      for (size_t i = 0; i < d.coords.size(); ++i)
        std::cout << "  beta[" << d.coords[i] << "] = " << Full{d.beta(static_cast<int>(i))}
                  << "   (e:beta2; by divergence, e:beta1: "
                  << Full{d.beta_by_divergence.size() ? d.beta_by_divergence(static_cast<int>(i))
                                                      : std::nan("")}
                  << ")\n";
    if (d.mu0.size())
      for (int i = 0; i < d.mu0.rows(); ++i) {
        std::cout << (i ? "        " : "  mu0 = ") << "[";
        for (int c = 0; c < d.mu0.cols(); ++c) std::cout << (c ? ", " : "") << Full{d.mu0(i, c)};
        std::cout << "]\n";
      }
    // The pairing is antisymmetric in its last two slots: j < l only.
    const std::vector<MatX>& P = pairing[k];
    for (std::size_t i = 0; i < P.size(); ++i)
      for (int j = 0; j < P[i].rows(); ++j)
        for (int l = j + 1; l < P[i].cols(); ++l)
          std::cout << "  <J(hl d" << d.coords[i] << "), Curv(d"
                    << d.coords[static_cast<std::size_t>(j)] << ", d"
                    << d.coords[static_cast<std::size_t>(l)] << ")> = " << Full{P[i](j, l)} << "\n";
  }
  return 0;
}

int run_measure(const SystemArgs& a) {
  const SystemInfo& info = registry().at(a.system);
  if (!info.measure)
    throw InputError("measure: system '" + a.system + "' has no measure computation");
  ParamMap params = mechanics::resolve_params(info, a.params);
  auto pts = mechanics::parse_at_points(info, a.at);
  std::string inputs;
  for (std::size_t k = 0; k < pts.size(); ++k)
    inputs +=
        (k ? "; " : "") + ("point " + std::to_string(k + 1) + ": ") + point_text(info, pts[k]);
  if (!a.params.empty()) inputs += (inputs.empty() ? "" : "; ") + given_params(a.params);
  mechanics::MeasureResult r =
      inputs.empty()
          ? info.measure(params, pts)
          : with_inputs(inputs, param_names(a.params), [&] { return info.measure(params, pts); });
  if (a.json) {
    nlohmann::json j;
    j["system"] = info.name;
    j["params"] = params_json(info, params);
    j["beta_closed"] = r.beta_closed;
    j["beta_exact"] = r.beta_exact;
    j["periods"] = r.periods;
    j["preserved_measure"] = r.preserved_measure;
    if (r.log_density && !pts.empty())
      j["log_density"] = *r.log_density;
    else
      j["log_density"] = nullptr;
    j["div_residual"] = r.div_residual ? num_or_null(*r.div_residual) : nlohmann::json(nullptr);
    j["closed_residual"] = r.closed_residual;
    j["density"] = r.density;
    nlohmann::json at = nlohmann::json::array();
    for (const auto& p : pts) at.push_back(point_json(info, p));
    j["at"] = at;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << info.name << ": beta " << (r.beta_closed ? "closed" : "NOT closed")
              << " (max |d beta| = " << Full{r.closed_residual} << "), "
              << (r.beta_exact ? "exact" : "NOT exact") << "\n";
    if (!r.periods.empty()) {
      std::cout << "  periods:";
      for (double p : r.periods) std::cout << " " << Full{p};
      std::cout << "\n";
    }
    std::cout << "  preserved measure: " << (r.preserved_measure ? "yes" : "no") << "  ("
              << r.density << ")\n";
    if (r.log_density)
      for (size_t i = 0; i < pts.size(); ++i) {
        std::cout << "  log N at " << point_text(info, pts[i]) << " : " << Full{(*r.log_density)[i]}
                  << "\n";
      }
    if (r.div_residual)
      std::cout << "  max |div(N X)| at sampled points: " << Full{*r.div_residual} << "\n";
  }
  return 0;
}

void add_common(CLI::App* sub, SystemArgs& a) {
  sub->add_option("SYSTEM", a.system, "system name (the list below; `nhdiff systems`)")->required();
  sub->add_option("--param", a.params, "parameter k=v (repeatable)");
  sub->add_option("--at", a.at, "point of the base: coord=v ... (on SO(3): w x y z)");
  sub->add_flag("--json", a.json, "JSON on stdout");
}

}  // namespace

void add_system_commands(CLI::App& app, int& exit_code) {
  auto* sys = app.add_subcommand("systems",
                                 "list the systems of this program, their parameters and defaults");
  auto json = std::make_shared<bool>(false);
  sys->add_flag("--json", *json, "JSON on stdout");
  sys->callback([&exit_code, json] { exit_code = run_systems(*json); });

  auto da = std::make_shared<SystemArgs>();
  auto* drift =
      app.add_subcommand("drift", "drift b of the reduced constrained Brownian motion (e:AM)");
  add_common(drift, *da);
  drift->callback([&exit_code, da] { exit_code = run_drift(*da); });

  auto ma = std::make_shared<SystemArgs>();
  auto* meas = app.add_subcommand("measure", "preserved-measure verdict (prop:pm)");
  add_common(meas, *ma);
  meas->callback([&exit_code, ma] { exit_code = run_measure(*ma); });
}

}  // namespace nhdiff::cli

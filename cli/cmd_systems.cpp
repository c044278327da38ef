// nhdiff systems / drift / measure — owned by the mechanics layer.
// Contract (DESIGN.md): `systems [--json]`,
// `drift SYSTEM [--param k=v ...] [--at coord=v ...] [--json]`,
// `measure SYSTEM [--param k=v ...] [--at coord=v ...] [--json]`.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "nhdiff/geometry/types.hpp"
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

int run_drift(const SystemArgs& a) {
  const SystemInfo& info = registry().at(a.system);
  if (!info.drift) throw InputError("drift: system '" + a.system + "' has no drift computation");
  ParamMap params = mechanics::resolve_params(info, a.params);
  auto pts = mechanics::parse_at_points(info, a.at);
  if (pts.size() > 1) throw InputError("drift: --at takes exactly one point");
  ParamMap at = pts.empty() ? default_point(info) : pts.front();
  mechanics::DriftResult d = info.drift(params, at);
  if (a.json) {
    nlohmann::json j;
    j["system"] = info.name;
    j["params"] = params_json(info, params);
    j["at"] = point_json(info, at);
    j["coords"] = d.coords;
    j["b"] = std::vector<double>(d.b.data(), d.b.data() + d.b.size());
    j["b_from_beta"] =
        std::vector<double>(d.b_from_beta.data(), d.b_from_beta.data() + d.b_from_beta.size());
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "drift b of " << info.name << " (convention-free, e:AM) at";
    for (const auto& c : info.at_coords) std::cout << " " << c << "=" << at.at(c);
    std::cout << "\n" << std::setprecision(12);
    for (size_t i = 0; i < d.coords.size(); ++i)
      std::cout << "  b[" << d.coords[i] << "] = " << d.b(static_cast<int>(i))
                << "   (mu0^-1 beta: " << d.b_from_beta(static_cast<int>(i)) << ")\n";
  }
  return 0;
}

int run_measure(const SystemArgs& a) {
  const SystemInfo& info = registry().at(a.system);
  if (!info.measure)
    throw InputError("measure: system '" + a.system + "' has no measure computation");
  ParamMap params = mechanics::resolve_params(info, a.params);
  auto pts = mechanics::parse_at_points(info, a.at);
  mechanics::MeasureResult r = info.measure(params, pts);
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
              << " (max |d beta| = " << r.closed_residual << "), "
              << (r.beta_exact ? "exact" : "NOT exact") << "\n";
    if (!r.periods.empty()) {
      std::cout << "  periods:";
      for (double p : r.periods) std::cout << " " << p;
      std::cout << "\n";
    }
    std::cout << "  preserved measure: " << (r.preserved_measure ? "yes" : "no") << "  ("
              << r.density << ")\n";
    if (r.log_density)
      for (size_t i = 0; i < pts.size(); ++i) {
        std::cout << "  log N at";
        for (const auto& c : info.at_coords) std::cout << " " << c << "=" << pts[i].at(c);
        std::cout << " : " << (*r.log_density)[i] << "\n";
      }
    if (r.div_residual)
      std::cout << "  max |div(N X)| at sampled points: " << *r.div_residual << "\n";
  }
  return 0;
}

void add_common(CLI::App* sub, SystemArgs& a) {
  sub->add_option("SYSTEM", a.system, "built-in system (see `nhdiff systems`)")->required();
  sub->add_option("--param", a.params, "parameter k=v (repeatable)");
  sub->add_option("--at", a.at, "point of the base: coord=v ... (on SO(3): w x y z)");
  sub->add_flag("--json", a.json, "JSON on stdout");
}

}  // namespace

void add_system_commands(CLI::App& app, int& exit_code) {
  auto* sys =
      app.add_subcommand("systems", "list the built-in systems, their parameters and defaults");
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

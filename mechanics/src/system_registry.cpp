// The built-in system list (system_registry.hpp).
#include "nhdiff/mechanics/system_registry.hpp"

#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace nhdiff::mechanics {

void SystemRegistry::add(SystemInfo info) {
  if (find(info.name)) throw std::logic_error("system registry: duplicate system " + info.name);
  systems_.push_back(std::move(info));
}

const SystemInfo* SystemRegistry::find(const std::string& name) const {
  for (const auto& s : systems_)
    if (s.name == name) return &s;
  return nullptr;
}

const SystemInfo& SystemRegistry::at(const std::string& name) const {
  if (const SystemInfo* s = find(name)) return *s;
  std::ostringstream os;
  os << "unknown system '" << name << "' (known:";
  for (const auto& s : systems_) os << " " << s.name;
  os << ")";
  throw InputError(os.str());
}

namespace {
SystemRegistry build_registry() {
  SystemRegistry reg;
  // One line per file that defines systems:
  add_mechanics_systems(reg);
  add_wheels_systems(reg);  // wheels, sphere (mechanics/src/wheels.cpp)
  return reg;
}

double parse_number(const std::string& text, const std::string& what) {
  return nhdiff::parse_real(text, what);  // strict: whole text, finite (numbers.hpp)
}
}  // namespace

std::vector<std::string> capabilities(const SystemInfo& info) {
  std::vector<std::string> out;
  if (info.drift) out.push_back("drift");
  if (info.measure) out.push_back("measure");
  if (info.simulate) out.push_back("simulate");
  if (info.plan) out.push_back("plan");
  return out;
}

SimulationSpec simulation_for(const SystemInfo& info, const ParamMap& params,
                              const ParamMap& start) {
  if (!info.simulate) {
    std::string why = info.simulate_unavailable.empty() ? "" : ": " + info.simulate_unavailable;
    throw InputError("simulate: system '" + info.name + "' has no stochastic model" + why);
  }
  return info.simulate(params, start);
}

VecX apply_start(const std::string& system, const std::vector<std::string>& names, VecX x0,
                 const ParamMap& start) {
  for (const auto& [k, v] : start) {
    int idx = -1;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == k) idx = static_cast<int>(i);
    if (idx < 0) {
      std::ostringstream os;
      os << "--start: unknown coordinate '" << k << "' of system " << system << " (known:";
      for (const auto& c : names) os << " " << c;
      os << ")";
      throw InputError(os.str());
    }
    if (!std::isfinite(v)) throw InputError("--start " + k + ": must be a finite number");
    x0(idx) = v;
  }
  return x0;
}

const SystemRegistry& system_registry() {
  static const SystemRegistry reg = build_registry();
  return reg;
}

namespace {
ParamMap default_params(const SystemInfo& info) {
  ParamMap out;
  for (const auto& p : info.params) out[p.name] = p.default_value;
  return out;
}
void check_param_name(const SystemInfo& info, const ParamMap& defaults, const std::string& k) {
  if (defaults.count(k)) return;
  std::ostringstream os;
  os << "--param: unknown parameter '" << k << "' of system " << info.name << " (known:";
  for (const auto& p : info.params) os << " " << p.name;
  os << ")";
  throw InputError(os.str());
}
}  // namespace

DriftResult drift_result(const ChaplyginModel& m, const VecX& x, std::vector<std::string> coords) {
  DriftResult r;
  r.coords = std::move(coords);
  r.b = m.drift(x);
  r.b_from_beta = m.drift_from_beta(x);
  r.mu0 = m.reduced_metric_base(x);
  r.beta = m.beta(x);
  r.beta_by_divergence = m.beta_by_divergence(x);
  return r;
}

ParamMap resolve_params(const SystemInfo& info, const std::vector<std::string>& kv) {
  ParamMap out = default_params(info);
  for (const auto& item : kv) {
    auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--param '" + item + "': expected k=v");
    std::string k = item.substr(0, eq);
    check_param_name(info, out, k);
    out[k] = parse_number(item.substr(eq + 1), "--param " + k);
  }
  return out;
}

ParamMap resolve_param_values(const SystemInfo& info, const ParamMap& values) {
  ParamMap out = default_params(info);
  for (const auto& [k, v] : values) {
    check_param_name(info, out, k);
    out[k] = nhdiff::check_real("--param " + k, v);
  }
  return out;
}

std::vector<ParamMap> parse_at_points(const SystemInfo& info, const std::vector<std::string>& at) {
  std::vector<ParamMap> points;
  ParamMap cur;
  std::vector<double> bare;
  auto known = [&](const std::string& k) {
    for (const auto& c : info.at_coords)
      if (c == k) return true;
    return false;
  };
  // A point is complete when it has every coordinate; a coordinate given
  // again starts the next point, so the message says which point lacks what.
  auto finish = [&](ParamMap& p) {
    for (const auto& c : info.at_coords)
      if (!p.count(c)) {
        std::string msg = "--at: point " + std::to_string(points.size() + 1) + " of system " +
                          info.name + " lacks " + c;
        msg += " (a repeated coordinate starts a new point; each point needs";
        for (const auto& k : info.at_coords) msg += " " + k;
        throw InputError(msg + ")");
      }
    points.push_back(p);
    p.clear();
  };
  for (const auto& item : at) {
    auto eq = item.find('=');
    if (eq == std::string::npos) {
      bare.push_back(parse_number(item, "--at"));
      if (static_cast<int>(bare.size()) == static_cast<int>(info.at_coords.size())) {
        ParamMap p;
        for (size_t i = 0; i < bare.size(); ++i) p[info.at_coords[i]] = bare[i];
        finish(p);
        bare.clear();
      }
      continue;
    }
    std::string k = item.substr(0, eq);
    if (!known(k)) {
      std::ostringstream os;
      os << "--at: unknown coordinate '" << k << "' of system " << info.name << " (known:";
      for (const auto& c : info.at_coords) os << " " << c;
      os << ")";
      throw InputError(os.str());
    }
    if (cur.count(k)) finish(cur);
    cur[k] = parse_number(item.substr(eq + 1), "--at " + k);
  }
  if (!bare.empty())
    throw InputError("--at: point " + std::to_string(points.size() + 1) + " of system " +
                     info.name + " has " + std::to_string(bare.size()) + " bare coordinate(s), " +
                     "it needs " + std::to_string(info.at_coords.size()));
  if (!cur.empty()) finish(cur);
  return points;
}

}  // namespace nhdiff::mechanics

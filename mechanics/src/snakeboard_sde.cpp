// Type-erased snakeboard SDEs (snakeboard_sde.hpp) and the `simulate` spec.
#include "nhdiff/mechanics/snakeboard_sde.hpp"

#include <cmath>

#include "nhdiff/mechanics/simulation.hpp"

namespace nhdiff::mechanics {

namespace {
// The rank of D drops, and the frame is undefined, on cos φ = 0: stop there.
std::function<bool(double, const VecX&)> away_from_singular_set(double delta) {
  if (delta == 0.0) return [](double, const VecX& x) { return x.allFinite(); };
  return
      [delta](double, const VecX& x) { return std::abs(std::cos(x(0))) >= delta && x.allFinite(); };
}
}  // namespace

VecX snakeboard_default_start() {
  VecX q0(5);
  q0 << 0.0, 0.0, 0.0, 0.0, 0.5;
  return q0;
}

stochastic::System snakeboard_gamma_system(const SnakeboardParams& p) {
  validate(p);
  auto sde = stochastic::make_sde(5, 3, stochastic::NoiseClass::general,
                                  stochastic::Calculus::stratonovich, SnakeboardGammaDrift{p},
                                  SnakeboardGammaNoise{p});
  sde.in_domain = away_from_singular_set(p.delta);
  return stochastic::erase<false>(sde, "snakeboard");
}

stochastic::System snakeboard_joint_system(const SnakeboardParams& p) {
  validate(p);
  auto sde = stochastic::make_sde(kSnakeboardJointDim, 3, stochastic::NoiseClass::general,
                                  stochastic::Calculus::stratonovich, SnakeboardJointDrift{p},
                                  SnakeboardJointNoise{p});
  sde.in_domain = away_from_singular_set(p.delta);
  return stochastic::erase<false>(sde, "snakeboard_joint");
}

stochastic::System snakeboard_printed_naive_system(const SnakeboardParams& p) {
  validate(p);
  auto sde = stochastic::make_sde(8, 2, stochastic::NoiseClass::general, stochastic::Calculus::ito,
                                  SnakeboardPrintedDrift{p}, SnakeboardPrintedNoise{p});
  return stochastic::erase<false>(sde, "snakeboard_printed_naive");
}

SimulationSpec snakeboard_simulation(const SnakeboardParams& p, const ParamMap& start) {
  SimulationSpec s;
  s.system = snakeboard_gamma_system(p);
  s.coords = snakeboard_coord_names();
  s.x0 = apply_start("snakeboard", s.coords, snakeboard_default_start(), start);
  if (p.delta > 0.0 && std::abs(std::cos(s.x0(0))) < p.delta)
    throw InputError("simulate snakeboard: --start phi must satisfy |cos(phi)| >= delta (" +
                     std::to_string(p.delta) +
                     "); cos(phi) = 0 is the singular set where D drops rank");
  s.t_end = 1.0;
  s.start_coords = s.coords;
  s.start = s.x0;
  s.default_scheme = "euler-heun";
  s.batch_schemes = {"euler-heun", "euler-maruyama", "weak2"};  // srk15 refuses general noise
  s.batch = [p, x0 = s.x0](const stochastic::EnsembleOptions& o, const std::string& scheme) {
    return snakeboard_gamma_batch_run(p, x0, o, scheme);
  };
  s.batch_pair = [p, x0 = s.x0](const stochastic::EnsembleOptions& o, const std::string& scheme,
                                int coarsen, const stochastic::CoupledObserve& observe,
                                int observe_dim) {
    return snakeboard_gamma_batch_pair(p, x0, o, scheme, coarsen, observe, observe_dim);
  };
  return s;
}

}  // namespace nhdiff::mechanics

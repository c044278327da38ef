#pragma once
// Noise classes of a Stratonovich/Itô system and the orders a scheme
// declares for each of them.
//
//   additive     — every noise field X_i depends on t only (not on x);
//   scalar       — one noise field (k = 1), any dependence on x;
//   diagonal     — k = dim and X_i = β_i(t, x_i) e_i (field i moves only
//                  coordinate i and depends only on it);
//   commutative  — the fields commute: [X_i, X_j] = 0 for all i, j;
//   general      — anything else.
//
// additive, scalar and diagonal noise are commutative; a system declares the
// most specific class it has (Sde::noise_class).  measured_noise_class() in
// sde.hpp checks the declaration numerically (Lie brackets by AD).
#include <cmath>
#include <limits>
#include <string>

namespace nhdiff::stochastic {

enum class NoiseClass { additive, scalar, diagonal, commutative, general };

/// Which solution a drift is written for / a scheme converges to.
enum class Calculus { stratonovich, ito };

/// "additive", "scalar", "diagonal", "commutative", "general".
const char* to_string(NoiseClass c);
/// "stratonovich", "ito".
const char* to_string(Calculus c);
/// Inverse of to_string(NoiseClass); throws InputError naming `what`.
NoiseClass parse_noise_class(const std::string& s, const std::string& what = "noise class");

/// True when every system of class `a` also belongs to class `b`
/// (additive ⊂ commutative ⊂ general, scalar ⊂ diagonal-like ⊂ commutative).
bool is_subclass(NoiseClass a, NoiseClass b);

/// Orders a scheme declares on one noise class.  supported = false means the
/// scheme refuses systems of that class; strong = NaN means the scheme is
/// not a pathwise (strong) approximation at all (e.g. weak2's discrete
/// increments).
struct Orders {
  bool supported = false;
  double strong = std::numeric_limits<double>::quiet_NaN();
  double weak = std::numeric_limits<double>::quiet_NaN();
};

inline constexpr NoiseClass kAllNoiseClasses[] = {NoiseClass::additive, NoiseClass::scalar,
                                                  NoiseClass::diagonal, NoiseClass::commutative,
                                                  NoiseClass::general};

}  // namespace nhdiff::stochastic

#pragma once
// Basic linear-algebra aliases shared by every layer. Dynamic sizes are the
// default; the scalar is a template parameter so that automatic
// differentiation types (ceres::Jet, nhdiff::ad::Dual) pass through.
#include <Eigen/Dense>
#include <stdexcept>

#include <string>
#include "nhdiff/abi.hpp"  // instruction-set agreement with the nhdiff build

namespace nhdiff {

template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
using VecX = Vec<double>;
using MatX = Mat<double>;

/// Error raised for bad input: the message names the parameter and the rule
/// it broke (singular metric at q = ..., non-positive step, ...).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Error raised when a computation leaves its domain (a path explodes, a
/// distribution drops rank along a trajectory).
class DomainError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Format a double vector as "(a, b, c)" for error messages.
std::string format_point(const VecX& q);

}  // namespace nhdiff

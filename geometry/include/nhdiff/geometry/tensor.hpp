#pragma once
// Small dense tensors of rank 3 and 4 with dynamic extent n in every slot.
#include <vector>

namespace nhdiff {

/// T(i, j, k), all indices in [0, n).  Used for Christoffel symbols
/// Γ^i_jk = T(i, j, k) and metric derivatives ∂_k μ_ij = T(k, i, j).
template <class S>
class Tensor3 {
 public:
  Tensor3() = default;
  explicit Tensor3(int n) : n_(n), data_(static_cast<size_t>(n) * n * n, S(0)) {}
  int dim() const { return n_; }
  S& operator()(int i, int j, int k) { return data_[(static_cast<size_t>(i) * n_ + j) * n_ + k]; }
  const S& operator()(int i, int j, int k) const {
    return data_[(static_cast<size_t>(i) * n_ + j) * n_ + k];
  }

 private:
  int n_ = 0;
  std::vector<S> data_;
};

/// T(i, j, k, l), all indices in [0, n).  Riemann: R^i_jkl = T(i, j, k, l).
template <class S>
class Tensor4 {
 public:
  Tensor4() = default;
  explicit Tensor4(int n) : n_(n), data_(static_cast<size_t>(n) * n * n * n, S(0)) {}
  int dim() const { return n_; }
  S& operator()(int i, int j, int k, int l) {
    return data_[((static_cast<size_t>(i) * n_ + j) * n_ + k) * n_ + l];
  }
  const S& operator()(int i, int j, int k, int l) const {
    return data_[((static_cast<size_t>(i) * n_ + j) * n_ + k) * n_ + l];
  }

 private:
  int n_ = 0;
  std::vector<S> data_;
};

}  // namespace nhdiff

// Lie-group construction of e:mot-G: bases and the Lie–Euler step.
#include "nhdiff/stochastic/lie_group_bm.hpp"

namespace nhdiff::stochastic {

geometry::lie::MatrixGroup so3_matrix_group() {
  geometry::lie::MatrixGroup g;
  for (const auto& E : geometry::lie::so3_basis()) g.basis.push_back(E);
  return g;
}

geometry::lie::MatrixGroup affine_matrix_group() {
  geometry::lie::MatrixGroup g;
  MatX E1 = MatX::Zero(2, 2), E2 = MatX::Zero(2, 2);
  E1(0, 0) = 1.0;
  E2(0, 1) = 1.0;
  g.basis = {E1, E2};
  return g;
}

MatX group_bm_step(const geometry::lie::MatrixGroup& grp, const MatX& C, const MatX& g,
                   const VecX& dW) {
  if (dW.size() != C.cols()) throw InputError("group_bm_step: dW must have one entry per basis vector c_i");
  VecX xi = C * dW;
  return g * grp.exp<double>(xi);
}

}  // namespace nhdiff::stochastic

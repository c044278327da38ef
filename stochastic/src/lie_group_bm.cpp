// Lie-group construction of e:mot-G: bases and the Lie–Euler step.
#include "nhdiff/stochastic/lie_group_bm.hpp"

#include "nhdiff/mutation.hpp"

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
  if (dW.size() != C.cols())
    throw InputError("group_bm_step: dW must have one entry per basis vector c_i");
  VecX xi = C * dW;
  if (NHDIFF_MUTANT("group_action_side")) return grp.exp<double>(xi) * g;
  return g * grp.exp<double>(xi);
}

System group_bm_system(const geometry::lie::MatrixGroup& grp, const MatX& C, bool orthogonal,
                       std::string name) {
  if (grp.basis.empty()) throw InputError("group_bm_system: the group has no algebra basis");
  if (C.rows() != grp.dof())
    throw InputError("group_bm_system: C must have one row per algebra basis vector");
  const int N = static_cast<int>(grp.basis[0].rows());
  std::vector<MatX> xi;
  for (int i = 0; i < C.cols(); ++i) xi.push_back(grp.hat<double>(VecX(C.col(i))));
  System sys;
  sys.name = std::move(name);
  sys.dim = N * N;
  sys.noise_dim = static_cast<int>(C.cols());
  sys.noise_class = sys.noise_dim == 1 ? NoiseClass::scalar : NoiseClass::general;
  sys.calculus = Calculus::stratonovich;
  sys.drift = [](double, const VecX& x, VecX& out) { out.setZero(x.size()); };
  sys.noise = [xi, N](double, const VecX& x, MatX& B) {
    const Eigen::Map<const MatX> g(x.data(), N, N);
    B.resize(N * N, static_cast<int>(xi.size()));
    for (std::size_t i = 0; i < xi.size(); ++i) {
      const MatX v = NHDIFF_MUTANT("group_action_side") ? MatX(xi[i] * g) : MatX(g * xi[i]);
      B.col(static_cast<int>(i)) = Eigen::Map<const VecX>(v.data(), N * N);
    }
  };
  LieStructure L;
  L.N = N;
  L.drift = [N](double, const MatX&, MatX& xi0) { xi0.setZero(N, N); };
  L.noise = [xi](double, const MatX&, std::vector<MatX>& out) { out = xi; };
  L.exp = [](const MatX& A) { return geometry::lie::matrix_exp<double>(A); };
  if (orthogonal) L.defect = [](const MatX& g) { return orthogonality_defect(g); };
  sys.lie = std::move(L);
  return sys;
}

}  // namespace nhdiff::stochastic

// The claim catalogue: every id of ../shared/CLAIMS.md with its paper
// reference and a one-line statement.  Generated once from CLAIMS.md;
// the test verify_tests.Catalogue checks it against that file when present.
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_catalogue(Registry& r) {
  r.add_catalogue_entry(
      "e:mot-G", "Sec. 1, (e:mot-G)",
      "Hamiltonian construction on a Lie group with left-invariant metric: δΓ = Σ X_{h^i} δW^i "
      "projects to the diffusion ½Σ u_i u_i = ½Δ + ½Σ∇_{u_i}u_i, which is Br...");
  r.add_catalogue_entry("e:mot-PG", "Sec. 1, (e:mot-PG)",
                        "The naive constrained equation δΓ = Σ P X_{h^i} δW^i has a generator that "
                        "depends on the chosen frame (demonstrate with two frames).");
  r.add_catalogue_entry(
      "hv_dec", "Sec. 2, (hv_dec)",
      "Horizontal/vertical split of T(TQ) by the Levi-Civita connection; the horizontal part "
      "satisfies `horiz_cond` — checked against parallel transport computed by...");
  r.add_catalogue_entry("e:C", "Sec. 2, (e:C)", "T(TQ)|D = C ⊕ C^Ω: rank C = 2r, C ∩ C^Ω = 0.");
  r.add_catalogue_entry("prop_Omega_formula", "Sec. 2, (prop_Omega_formula)",
                        "Global formula `Omega_expression` equals the coordinate form "
                        "`riemannian_omega` / `formula`.");
  r.add_catalogue_entry("second_c", "Sec. 2, (second_c)",
                        "Description of C^Ω through K∘P_ver and Tτ∘P_hor landing in D^⊥.");
  r.add_catalogue_entry("e:Pi", "Sec. 2, (e:Pi)", "T(τ∘ι)∘P = Π∘T(τ∘ι).");
  r.add_catalogue_entry("sec2:nh-dynamics", "Sec. 2",
                        "X^C_H = P X_H reproduces the Lagrange–d'Alembert equations (compare with "
                        "an independent multiplier formulation).");
  r.add_catalogue_entry(
      "e:C-G", "Sec. 2, (e:C-G)",
      "For a G-Chaplygin system, C is the horizontal space of the induced connection on D.");
  r.add_catalogue_entry("sec2:mu0-isometry", "Sec. 2",
                        "T_qπ : (D_q, μ) → (T_xM, μ0) is an isometry; μ0 is well defined on M.");
  r.add_catalogue_entry("e:JK", "Sec. 2, (e:JK)",
                        "Ξ is independent of the point q in the fibre; for abelian G it equals "
                        "`correction_form_abelian`.");
  r.add_catalogue_entry("prop:comp", "Sec. 2, (prop:comp)",
                        "Ω^C descends to Ω_nh = Ω_M − Ξ; X^C_h is Tπ-related to X^nh_{h0}.");
  r.add_catalogue_entry("lm:nh-vf", "Sec. 2, (lm:nh-vf)",
                        "Tτ_M X = Tτ_M X_0 = u_x; vertical part of X − X_0 as stated.");
  r.add_catalogue_entry(
      "sasaki_metric", "Sec. 2, (sasaki_metric)",
      "Sasaki metric σ, built from Tτ and K (in coordinates it is not block-diagonal: its "
      "off-diagonal block is μΓ̃ with Γ̃ⁱ_k = Γⁱ_jk q̇ʲ): properties (i)–(iii) to...");
  r.add_catalogue_entry(
      "sigma_volume", "Sec. 2, (sigma_volume)",
      "vol_σ = Ω^m / m! (with the symplectic orientation), for the σ built from Tτ and K.");
  r.add_catalogue_entry("e:N1", "Sec. 2, (e:N1)", "£_X(N vol_σ) = 0 ⇔ ⟨d log N, X⟩ + div X = 0.");
  r.add_catalogue_entry("lem:div", "Sec. 2, (lem:div)",
                        "div_{vol_σ} X is fibrewise linear and equals `div_formula`.");
  r.add_catalogue_entry("e:beta2", "Sec. 2, (e:beta2)",
                        "The two expressions of β (`e:beta1`, `e:beta2`) agree.");
  r.add_catalogue_entry("prop:pm", "Sec. 2, (prop:pm)",
                        "A preserved measure exists iff β is exact; then N = e^F and div(N X) = 0");
  r.add_catalogue_entry(
      "e:A-thm", "Sec. 3, (e:A-thm)",
      "The diffusion of a Stratonovich equation has generator X_0 + ½ Σ X_i X_i.");
  r.add_catalogue_entry(
      "sec3:strat-ito", "Sec. 3",
      "Stratonovich ↔ Itô conversion (correction ½ Σ (DX_i) X_i) agrees with simulation.");
  r.add_catalogue_entry(
      "e:hor-om-coord", "Sec. 3, (e:hor-om-coord)",
      "Horizontal lift on the orthonormal frame bundle in coordinates; L_i are O(d)-equivariant.");
  r.add_catalogue_entry("e:SL", "Sec. 3, (e:SL)",
                        "Eells–Elworthy–Malliavin: ρ∘Γ is Brownian motion (generator ½Δ), checked "
                        "on a compact curved surface (S²) and a non-compact one (H²).");
  r.add_catalogue_entry(
      "prop:S-equiv", "Sec. 3, (prop:S-equiv)",
      "Equivariant reduction: A preserves G-invariant functions and π*(A_0 f) = A(π* f); the "
      "projected process is the A_0-diffusion (radial part of Brownian motion ...");
  r.add_catalogue_entry(
      "sec3:calogero-moser", "Sec. 3",
      "Stochastic Calogero–Moser: Brownian motion on a compact Lie algebra reduced by the adjoint "
      "action gives the eigenvalue (Dyson-type) diffusion.");
  r.add_catalogue_entry("e:re", "Sec. 3, (e:re)",
                        "Reconstruction Γ_t = g_t · x^h_t holds path by path.");
  r.add_catalogue_entry(
      "prop:mean-re", "Sec. 3, (prop:mean-re)",
      "The mean of the reconstruction process solves the stated left-invariant ODE.");
  r.add_catalogue_entry(
      "thm:Kol", "Sec. 3, (thm:Kol)",
      "(1)–(4): symmetric ⇔ b gradient; b = grad log φ ⇒ φ-symmetric and A*φ = 0; reversible ⇔ "
      "symmetric with equilibrium; on compact M the equilibrium exists and s...");
  r.add_catalogue_entry(
      "epr", "Sec. 3, (epr)",
      "Entropy production rate (from the stationary start) vanishes exactly for the reversible "
      "diffusions (compact M), and is positive otherwise; for A = ½Δ + ½b it...");
  r.add_catalogue_entry(
      "e:equ", "Sec. 4, (e:equ)",
      "S^{DF} is O(d)-equivariant, so the constrained process on the frame bundle projects to Q.");
  r.add_catalogue_entry("e:Pi-Pi", "Sec. 4, (e:Pi-Pi)", "Π∘Tρ = Tρ∘Π_F.");
  r.add_catalogue_entry(
      "prop:Gamma-nh", "Sec. 4, (prop:Gamma-nh)",
      "Generator of constrained Brownian motion is ½ Σ (Πu_i)(Πu_i) − ½ Σ Π∇_{Πu_i}u_i, "
      "independent of the orthonormal frame; confirmed by simulation on the frame b...");
  r.add_catalogue_entry("e:nabla-nh", "Sec. 4, (e:nabla-nh)",
                        "∇^nh_X Y = Π∇_X Y for sections Y of D.");
  r.add_catalogue_entry(
      "cor:nh-diff", "Sec. 4, (cor:nh-diff)",
      "Constrained Brownian motion is a ∇^nh-martingale: its ∇^nh-drift vanishes.");
  r.add_catalogue_entry("e:AM", "Sec. 4, (e:AM)", "For G-Chaplygin systems A^M = ½Δ^{μ0} + ½ b.");
  r.add_catalogue_entry("lem:b", "Sec. 4, (lem:b)", "b = μ0^{-1} β.");
  r.add_catalogue_entry(
      "thm:chap-diff", "Sec. 4, (thm:chap-diff)",
      "Preserved measure ⇔ Γ^M symmetric; with b = grad log N the diffusion is N-symmetric.");
  r.add_catalogue_entry("thm:main", "Sec. 4, (thm:main)",
                        "On compact M: preserved measure ⇔ Γ^M time-reversible ⇔ zero entropy "
                        "production; the equilibrium is N vol / ∫N.");
  r.add_catalogue_entry("e:xi_i", "Sec. 5, (e:xi_i)",
                        "Two-wheeled robot: D = ker A = span{ξ1, ξ2}.");
  r.add_catalogue_entry("sec5:robot-JK", "Sec. 5",
                        "⟨J(q, v¹ξ1 + v²ξ2), Curv(∂ψ1, ∂ψ2)⟩ = m0 l R³/(4c²) (v² − v¹).");
  r.add_catalogue_entry("e:u_i", "Sec. 5, (e:u_i)", "The Gram–Schmidt frame u1, u2 of μ0.");
  r.add_catalogue_entry(
      "e:b-rob", "Sec. 5, (e:b-rob)",
      "The drift vector b of the robot; b is not a gradient for l ≠ 0, so no preserved measure "
      "(the stochastic consequence, no reversibility, belongs to `thm:main`).");
  r.add_catalogue_entry("sec5:robot-backward-drift", "Sec. 5",
                        "Σ u_a^h u_a^h q^i = 0 and E[q_t] is the horizontal lift of the integral "
                        "curve of ½ b (the cart drifts backwards).");
  r.add_catalogue_entry(
      "e:A^u", "Sec. 5, (e:A^u)",
      "Noisy wheels: κ = (D2 − D1) R² / (8c) and the stated E[x_t], E[y_t], against Monte Carlo, "
      "with the paper's data ρ = 1, D1 = 1.2, D2 = 0.8, R = 0.3, c = 0.1.");
  r.add_catalogue_entry("e:sb_cbm", "Sec. 5, (e:sb_cbm)",
                        "Snakeboard: D = span{∂φ, ∂ψ, s}; u1, u2, u3 orthonormal; ∇u1 u1 = 0, ∇u2 "
                        "u2, ∇u3 u3 ∈ D^⊥, hence Π∇_{Πu_a}u_a = 0.");
  r.add_catalogue_entry("e:sb_X", "Sec. 5, (e:sb_X)", "The projected equation for X = π∘Γ^u.");
  r.add_catalogue_entry("e:XIto", "Sec. 5, (e:XIto)",
                        "The Itô form of the horizontal process X^h.");
  r.add_catalogue_entry("e:E[g]", "Sec. 5, (e:E[g])", "The mean reconstruction ODE for E[g^X_t].");
  r.add_catalogue_entry("e:Z", "Sec. 5, (e:Z)",
                        "Z_t = E[g_t]·X^h_t against direct Monte Carlo of Γ^u (through the linear "
                        "action on homogeneous coordinates, since E[g_t] need not lie in G)");
  r.add_catalogue_entry(
      "ex:chaplygin-ball", "Sec. 5, (ex:chaplygin-ball)",
      "Chaplygin's ball (G = R², base SO(3)), a G-Chaplygin system with a known preserved measure "
      "and a non-zero exact β: β exact, N matches the known density (rela...");
}

}  // namespace nhdiff::verify

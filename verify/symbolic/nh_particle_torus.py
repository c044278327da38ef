#!/usr/bin/python3
"""Symbolic anchor for the measure-exists branch of thm:chap-diff and thm:main on a base with b != 0.

The system: the generalised non-holonomic particle of mechanics/systems/nh_particle.hpp with a = 0,
q = (x, y, z), Euclidean metric mu = I, constraint z' = f(y) x' with f(y) = eps sin(y)
(D = ker A, A = dz - f dx), G = R acting by z-translations (generator d_z).  Nothing depends on x and
f is 2 pi-periodic, so the base is the torus T^2 = (R/2piZ)^2 with coordinates (x, y).

Derived here from the input data only (the definitions the library uses; see user_system.py for the
same steps on R^2):
  * hor d_x, hor d_y in ker A;  mu0 = H^T mu H;  Curv(X, Y) = -A([hor X, hor Y]);  J(v) = mu(v, d_z);
  * beta by e:beta2 (through sum_a u_a u_a^T = mu0^{-1});
  * b by the convention-free formula of e:AM, b = sum_a (nabla^{mu0}_{u_a} u_a - T pi Pi nabla^mu_{hl u_a} hl u_a);
  * the preserved density WITHOUT beta, from the Lagrange-d'Alembert equations: N = e^F with
    div(N X) = 0 for the Liouville volume of mu0, N(0) = 1 (the library's normalisation); the periods of
    beta over the two cycles of T^2 vanish (so the measure exists on the torus, not only on R^2);
  * the equilibrium of the base diffusion A = 1/2 Delta^{mu0} + 1/2 b (e:AM, thm:chap-diff): the
    Fokker-Planck operator in coordinates, L*p = 1/2 d_i d_j (a^ij p) - d_i (c^i p) with a = mu0^{-1},
    c^i = 1/2 b^i - 1/2 mu0^jk Gamma^i_jk (stochastic/kolmogorov.hpp), applied to p = N sqrt(det mu0)
    is 0; Z = int_{T^2} N vol_{mu0} in closed form; phi = N / Z (density w.r.t. vol_{mu0}); the
    probability current J = 1/2 (b phi - grad_{mu0} phi) vanishes identically (detailed balance), hence
    the entropy production 1/2 int |b - grad log phi|^2 phi vol = 0;
  * the sign-flipped alternative -b (a plausible sign mistake): -b = grad log(1/N) is again a gradient,
    so its equilibrium is phi_flip = N^{-1} / Z_flip (derived the same way: L*_{-b} p_flip = 0) with
    zero current and zero entropy production, but phi_flip / phi is not constant: the flipped sign is
    detected by the equilibrium density, not by J or e_p.  N vol is not stationary for -b: its current
    under -b is -grad_{mu0} phi (given here as |J|_{mu0} at the points).
Note N vol_{mu0} = dx dy: the equilibrium is Lebesgue-uniform on T^2 (p = 1/(4 pi^2)), while phi, its
density w.r.t. vol_{mu0}, is (1 + eps^2 sin^2 y)^(-1/2) / (4 pi^2).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor_common  # noqa: E402

NAME = "nh_particle_torus"

PARAM_SETS = [{"eps": 1.5}, {"eps": 0.6}]
# base points (x, y) on T^2 at which b, log N, phi are given
POINTS = [[0.0, 0.0], [0.3, 0.7], [1.9, 1.5707963267948966], [3.1, 2.4], [4.4, 3.6], [5.7, 4.7], [2.2, 5.5],
          [6.0, 6.2]]


def compute():
    import sympy as sp

    eps = sp.Symbol("eps", positive=True)
    x, y, z = sp.symbols("x y z", real=True)
    q = [x, y, z]
    n, m = 3, 2
    f = eps * sp.sin(y)
    # --- input data -------------------------------------------------------
    mu = sp.eye(3)
    A = sp.Matrix([[-f, 0, 1]])
    Z = sp.Matrix([0, 0, 1])
    # --- derived ----------------------------------------------------------
    A_is_connection = sp.simplify(A * Z)[0, 0] == 1
    H = sp.zeros(n, m)
    for i in range(m):
        w = sp.Symbol("w")
        vec = sp.Matrix([1 if i == 0 else 0, 1 if i == 1 else 0, w])
        sol = sp.solve(list(A * vec), [w], dict=True)[0]
        H[:, i] = vec.subs(sol)
    mu0 = sp.simplify(H.T * mu * H)
    G = sp.simplify(mu0.inv())

    def jac(V):
        return V.jacobian(q)

    def bracket(X, Y):
        return sp.simplify(jac(Y) * X - jac(X) * Y)

    def curv(X, Y):
        return sp.simplify(-A * bracket(X, Y))[0, 0]

    def J(v):
        return (Z.T * mu * v)[0, 0]

    beta = sp.zeros(1, m)
    for k in range(m):
        beta[0, k] = sum(G[i, l] * J(H[:, i]) * curv(H[:, k], H[:, l]) for i in range(m) for l in range(m))
    beta = sp.simplify(beta)

    def christoffel(g, coords):
        gi = g.inv()
        d = len(coords)
        return [[[sp.simplify(sum(gi[a, l] * (sp.diff(g[l, j], coords[k]) + sp.diff(g[l, k], coords[j])
                                              - sp.diff(g[j, k], coords[l])) for l in range(d)) / 2)
                  for k in range(d)] for j in range(d)] for a in range(d)]

    base = [x, y]
    Gam0 = christoffel(mu0, base)
    b = sp.zeros(m, 1)
    for i in range(m):
        for j in range(m):
            nab0 = sp.Matrix([Gam0[a][i][j] for a in range(m)])
            nabQ = jac(H[:, j]) * H[:, i]  # mu flat
            b += G[i, j] * (nab0 - G * (H.T * mu * nabQ))
    b = sp.simplify(b)
    lem_b = sp.simplify(mu0 * b - beta.T) == sp.zeros(m, 1)
    b_nonzero = sp.simplify(b[1]) != 0

    # Preserved density from the equations of motion (no beta).
    xd, yd, lam = sp.symbols("xd yd lam", real=True)
    acc = sp.Matrix([-lam * f, 0, lam])
    lam_sol = sp.solve(sp.Eq(acc[2] - f * acc[0] - sp.diff(f, y) * yd * xd, 0), lam)[0]
    X = sp.Matrix([xd, yd, sp.simplify(acc[0].subs(lam, lam_sol)), 0])
    zc = [x, y, xd, yd]
    Ff = sp.Function("F")
    rho = mu0.det()
    div = sp.simplify(sum(sp.diff(rho * sp.exp(Ff(y)) * X[i], zc[i]) for i in range(4)) / (rho * sp.exp(Ff(y))))
    dF = sp.solve(div, sp.Derivative(Ff(y), y))[0]
    div_zero = sp.simplify(div.subs(sp.Derivative(Ff(y), y), dF)) == 0
    logN = -sp.log(1 + f**2) / 2
    # F' = dF and F(0) = 0 identify F with logN
    logN_is_F = sp.simplify(sp.diff(logN, y) - dF) == 0 and logN.subs(y, 0) == 0
    dF_is_beta = beta[0, 0] == 0 and sp.simplify(dF - beta[0, 1]) == 0
    # periods of beta over the cycles of T^2 (x-cycle: beta_x = 0; y-cycle: int_0^{2pi} beta_y dy)
    period_y = sp.simplify(sp.integrate(sp.diff(logN, y), (y, 0, 2 * sp.pi)))
    periods_zero = beta[0, 0] == 0 and period_y == 0
    N = sp.exp(logN)

    # Equilibrium of A = 1/2 Delta^{mu0} + 1/2 b by the Fokker-Planck operator in coordinates.
    sq = sp.sqrt(mu0.det())

    def fokker_planck(p, drift):
        c = [drift[i] / 2 - sum(G[j, k] * Gam0[i][j][k] for j in range(m) for k in range(m)) / 2
             for i in range(m)]
        out = sum(sp.diff(G[i, j] * p, base[i], base[j]) for i in range(m) for j in range(m)) / 2
        out -= sum(sp.diff(c[i] * p, base[i]) for i in range(m))
        return sp.simplify(out)

    p_plus = sp.simplify(N * sq)
    fp_plus_zero = fokker_planck(p_plus, b) == 0
    Zc = sp.simplify(sp.integrate(sp.integrate(p_plus, (x, 0, 2 * sp.pi)), (y, 0, 2 * sp.pi)))
    phi = N / Zc

    def current(ph, drift):
        grad = G * sp.Matrix([sp.diff(ph, v) for v in base])
        return sp.simplify((drift * ph - grad) / 2)

    J_plus = current(phi, b)
    current_zero = J_plus == sp.zeros(m, 1)
    # sign-flipped alternative
    p_flip = sp.simplify(sq / N)
    fp_flip_zero = fokker_planck(p_flip, -b) == 0
    fp_wrong = fokker_planck(p_plus, -b)  # N vol under -b: not stationary
    Zf = sp.simplify(sp.integrate(sp.integrate(p_flip, (x, 0, 2 * sp.pi)), (y, 0, 2 * sp.pi)))
    phi_flip = sp.simplify(1 / N / Zf)
    J_flip = current(phi_flip, -b)
    flip_current_zero = J_flip == sp.zeros(m, 1)
    J_wrong = current(phi, -b)  # current of the claimed phi under -b
    J_wrong_norm = sp.sqrt(sp.simplify((J_wrong.T * mu0 * J_wrong)[0, 0]))

    def num(e, P, pt=None):
        sub = {eps: sp.Float(P["eps"], 30)}
        if pt is not None:
            sub.update({x: sp.Float(pt[0], 30), y: sp.Float(pt[1], 30)})
        return float(sp.N(e.subs(sub), 30))

    sets = []
    for P in PARAM_SETS:
        sets.append({
            "params": P,
            "points": POINTS,
            "b": [[num(b[0], P, pt), num(b[1], P, pt)] for pt in POINTS],
            "log_density": [num(logN, P, pt) for pt in POINTS],
            "Z": num(Zc, P),
            "phi": [num(phi, P, pt) for pt in POINTS],
            "Z_flip": num(Zf, P),
            "phi_flip": [num(phi_flip, P, pt) for pt in POINTS],
            "current_of_phi_under_minus_b": [num(J_wrong_norm, P, pt) for pt in POINTS],
            # the extremes of phi_flip/phi - 1 over T^2 (at sin y = 0 and sin^2 y = 1)
            "flip_ratio_minus_one_range": [num(phi_flip / phi - 1, P, [0.0, 0.0]),
                                           num(phi_flip / phi - 1, P, [0.0, float(sp.pi / 2)])],
        })
    return {
        "closed_forms": {
            "mu0": str(mu0.tolist()),
            "beta": str(beta.tolist()),
            "b": str(b.T.tolist()),
            "log_density": str(logN),
            "Z": str(Zc),
            "phi": str(phi),
            "phi_flip": str(phi_flip),
            "fokker_planck_of_N_vol_under_minus_b": str(fp_wrong),
            "current_of_phi_under_minus_b": str(J_wrong.T.tolist()),
        },
        "numbers": {"param_sets": sets},
        "checks": {
            "A_is_connection": A_is_connection,
            "lem_b": lem_b,
            "b_nonzero": b_nonzero,
            "div_NX_zero": div_zero,
            "density_from_motion_is_log_density": logN_is_F,
            "dF_is_beta": dF_is_beta,
            "periods_zero": periods_zero,
            "fokker_planck_of_N_vol_zero": fp_plus_zero,
            "current_zero": current_zero,
            "flip_fokker_planck_zero": fp_flip_zero,
            "flip_current_zero": flip_current_zero,
            "N_vol_not_stationary_under_minus_b": fp_wrong != 0,
        },
        "notes": "T^2 base (a = 0): beta = d(-1/2 log(1 + eps^2 sin^2 y)) is exact on the torus, N = (1 + eps^2 "
                 "sin^2 y)^(-1/2) w.r.t. the Liouville volume of mu0, N vol_{mu0} = dx dy, Z = 4 pi^2; with -b the "
                 "equilibrium is 1/N (a gradient drift again: J = 0, e_p = 0) and differs from N.",
    }


if __name__ == "__main__":
    sys.exit(anchor_common.main(NAME, compute))

#!/usr/bin/python3
"""Symbolic anchor for the two-wheeled robot (paper Section 5.1).

Claims: e:b-rob (the drift b of the Chaplygin diffusion A^M = 1/2 Delta^{mu0} + 1/2 b)
and sec5:robot-JK (the pairing <J(q, v1 xi1 + v2 xi2), Curv(d_psi1, d_psi2)>).

Input data only, as in the paper / mechanics/include/nhdiff/mechanics/systems/robot.hpp:
  * the metric mu on Q = T^2 x SE(2), q = (psi1, psi2, x, y, theta);
  * the se(2)-valued constraint form A (D = ker A);
  * the LEFT action of SE(2), (a, b, phi).(x, y, theta) = (R_phi (x, y) + (a, b), theta + phi).
Everything else is derived here:
  * xi1, xi2 = the basis of ker A with d_psi-components (1, 0), (0, 1) (= hor d_psi_i);
  * the generators zeta_eta from d/dt exp(t eta).q, and A(zeta_eta) = eta (A is a connection);
  * Curv(X, Y) = -A([hor X, hor Y])  (CLAIMS.md convention; bracket [X,Y]^i = X^j d_j Y^i - Y^j d_j X^i);
  * J(q, v).eta = mu(v, zeta_eta(q));
  * mu0 = Xi^T mu Xi (the metric of M = T^2 making T pi|D an isometry); sums over a mu0-orthonormal
    frame (u_a) are taken through sum_a u_a u_a^T = mu0^{-1} (frame independent);
  * b by the convention-free formula of e:AM:
        b = sum_a (nabla^{mu0}_{u_a} u_a - T pi(Pi nabla^mu_{hl u_a} hl u_a)),
    Levi-Civita nabla^mu from the Christoffel symbols of mu, Pi the mu-orthogonal projection onto D;
  * beta by the frame formula used in the proof of lem:b,
        beta = sum_{a,b} <J(hl u_a), Curv(u_b, u_a)> mu0(u_b, .),
    and the check mu0(b) = beta (lem:b) under the curvature convention above.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor_common  # noqa: E402

NAME = "robot_chaplygin"

# Fixed parameter sets: the library defaults (RobotParams in robot.hpp) and two others
# with J0*m > (m0*l)^2 (mu positive definite); l < 0 included.
PARAM_SETS = [
    {"m0": 1.0, "mw": 0.1, "Jw": 0.02, "J0": 0.3, "l": 0.1, "R": 0.3, "c": 0.2},
    {"m0": 1.3, "mw": 0.07, "Jw": 0.031, "J0": 0.45, "l": -0.17, "R": 0.21, "c": 0.26},
    {"m0": 0.8, "mw": 0.12, "Jw": 0.015, "J0": 0.22, "l": 0.05, "R": 0.35, "c": 0.15},
]
# points q at which point-dependent intermediate results are checked numerically
POINTS = [[0.3, -0.2, 0.5, -1.1, 0.7], [2.0, 1.0, -0.4, 0.9, -2.3]]


def input_data():
    """The input data: the parameter symbols (by name), the chart q, the
    metric mu and the rows of the constraint form A.  Also the description
    python/tests/test_user_systems.py gives nhdiff.chaplygin_system."""
    import sympy as sp

    m0, mw, Jw, J0, R, c = sp.symbols("m0 mw Jw J0 R c", positive=True)
    l = sp.Symbol("l", real=True)
    psi1, psi2, x, y, th = sp.symbols("psi1 psi2 x y theta", real=True)
    q = [psi1, psi2, x, y, th]
    m = m0 + 2 * mw
    n = 5
    mu = sp.zeros(n, n)
    mu[0, 0] = mu[1, 1] = Jw
    mu[2, 2] = mu[3, 3] = m
    mu[4, 4] = J0
    mu[3, 4] = mu[4, 3] = m0 * l * sp.cos(th)
    mu[2, 4] = mu[4, 2] = -m0 * l * sp.sin(th)
    h, k = R / 2, R / (2 * c)
    A = sp.Matrix([
        [h * sp.cos(th) + k * y, h * sp.cos(th) - k * y, 1, 0, y],
        [h * sp.sin(th) - k * x, h * sp.sin(th) + k * x, 0, 1, -x],
        [k, -k, 0, 0, 1],
    ])
    return {"m0": m0, "mw": mw, "Jw": Jw, "J0": J0, "l": l, "R": R, "c": c}, q, mu, A


def compute():
    import sympy as sp

    p, q, mu, A = input_data()
    m0, mw, Jw, J0, l, R, c = (p[k] for k in ("m0", "mw", "Jw", "J0", "l", "R", "c"))
    v1, v2 = sp.symbols("v1 v2", real=True)
    psi1, psi2, x, y, th = q
    m = m0 + 2 * mw
    n = 5
    h = R / 2
    tt = sp.Symbol("t", real=True)

    def left_action(g, qq):
        a, b, ph = g
        return [qq[0], qq[1],
                sp.cos(ph) * qq[2] - sp.sin(ph) * qq[3] + a,
                sp.sin(ph) * qq[2] + sp.cos(ph) * qq[3] + b,
                qq[4] + ph]

    # exp(t e_x), exp(t e_y): translations; exp(t e_theta): rotation about the origin.
    exps = [(tt, 0, 0), (0, tt, 0), (0, 0, tt)]
    Z = sp.zeros(n, 3)
    for j, g in enumerate(exps):
        col = [sp.diff(e, tt).subs(tt, 0) for e in left_action(g, q)]
        for i in range(n):
            Z[i, j] = sp.simplify(col[i])

    # --- derived ----------------------------------------------------------
    # horizontal lifts hor(d_psi_i): the element of ker A with psi-part e_i
    Xi = sp.zeros(n, 2)
    for i in range(2):
        w = sp.Matrix(sp.symbols("w0:3"))
        vec = sp.Matrix([1 if i == 0 else 0, 1 if i == 1 else 0, w[0], w[1], w[2]])
        sol = sp.solve(list(A * vec), list(w), dict=True)[0]
        Xi[:, i] = sp.simplify(vec.subs(sol))
    xi_printed = sp.Matrix([[1, 0], [0, 1],
                            [-h * sp.cos(th), -h * sp.cos(th)],
                            [-h * sp.sin(th), -h * sp.sin(th)],
                            [-R / (2 * c), R / (2 * c)]])
    xi_is_printed = sp.simplify(Xi - xi_printed) == sp.zeros(n, 2)
    A_is_connection = sp.simplify(A * Z - sp.eye(3)) == sp.zeros(3, 3)

    def jac(V):
        return V.jacobian(q)

    def bracket(X, Y):
        return sp.simplify(jac(Y) * X - jac(X) * Y)

    def curv(X, Y):  # X, Y horizontal fields on Q
        return sp.simplify(-A * bracket(X, Y))

    def J(v):  # momentum map, components in the basis (e_x, e_y, e_theta) of se(2)*
        return Z.T * mu * v  # simplified only in the scalar pairings below

    C12 = curv(Xi[:, 0], Xi[:, 1])
    vvec = v1 * Xi[:, 0] + v2 * Xi[:, 1]
    pairing = sp.factor(sp.trigsimp(sp.expand((J(vvec).T * C12)[0, 0])))
    pairing_printed = m0 * l * R**3 / (4 * c**2) * (v2 - v1)

    # reduced metric mu0 (T pi|D : (D, mu) -> (TM, mu0) an isometry).  For ANY mu0-orthonormal frame
    # (u_a) of M (e.g. the Gram-Schmidt frame e:u_i) sum_a u_a u_a^T = mu0^{-1}; b and beta below are
    # quadratic in the frame, so they are computed with mu0^{-1} and no square roots.
    mu0 = sp.simplify(Xi.T * mu * Xi)
    mu0_constant = all(sp.diff(mu0[i, j], s) == 0 for i in range(2) for j in range(2) for s in q)
    G = sp.simplify(mu0.inv())  # sum_a u_a u_a^T

    # Levi-Civita of mu through the Koszul formula, lowered: mu(nabla_X Y, .) = mu(DY X, .) + Gamma_low(X, Y)
    # with Gamma_low[l](X, Y) = 1/2 (d_j mu_lk + d_k mu_lj - d_l mu_jk) X^j Y^k.
    dmu = [[[sp.diff(mu[a, bb], q[kk]) for kk in range(n)] for bb in range(n)] for a in range(n)]

    def nabla_low(X, Y):
        JY = jac(Y)
        out = mu * (JY * X)
        for L in range(n):
            out[L] += sum((dmu[L][kk][j] + dmu[L][j][kk] - dmu[j][kk][L]) * X[j] * Y[kk]
                          for j in range(n) for kk in range(n)) / 2
        return out

    # Pi = mu-orthogonal projection onto D = Xi mu0^{-1} Xi^T mu; T pi(Pi v) = mu0^{-1} Xi^T mu v
    # (T pi reads off the psi-components, T pi Xi = I).
    Tpi = sp.Matrix([[1, 0, 0, 0, 0], [0, 1, 0, 0, 0]])
    Pi_is_projection = sp.simplify(Tpi * Xi - sp.eye(2)) == sp.zeros(2, 2)
    # b = sum_a (nabla^{mu0}_{u_a} u_a - T pi Pi nabla^mu_{hl u_a} hl u_a); the first term vanishes
    # since mu0 and the u_a have constant coefficients in (psi1, psi2).
    b = sp.zeros(2, 1)
    for i in range(2):
        for j in range(2):
            b += -G[i, j] * (G * (Xi.T * nabla_low(Xi[:, i], Xi[:, j])))
    b = sp.simplify(b)

    # beta = sum_{a,b} <J(hl u_a), Curv(u_b, u_a)> mu0(u_b, .) = sum_{i,l} G_il <J(xi_i), Curv(xi_k, xi_l)> dpsi^k
    beta = sp.zeros(1, 2)
    for kk in range(2):
        beta[0, kk] = sum(G[i, L] * sp.trigsimp(sp.expand((J(Xi[:, i]).T * curv(Xi[:, kk], Xi[:, L]))[0, 0]))
                          for i in range(2) for L in range(2))
    beta = sp.simplify(beta)
    lem_b = sp.simplify(mu0 * b - beta.T) == sp.zeros(2, 1)
    # the opposite curvature convention (+A([hor X, hor Y])) flips beta but not b: lem:b then fails
    lem_b_other_convention = sp.simplify(mu0 * b + beta.T) == sp.zeros(2, 1)

    b_coef = sp.factor(sp.simplify(b[0]))
    b_equal_components = sp.simplify(b[0] - b[1]) == 0
    b_printed_coef = l * m0 * R**3 / (Jw * (4 * c**2 * Jw + m * 2 * c**2 * R**2 + 2 * J0 * R**2) + m * J0 * R**4)
    ratio_b = sp.simplify(b_coef / b_printed_coef)
    ratio_pair = sp.simplify(pairing / pairing_printed)

    # --- numbers ------------------------------------------------------------
    def num(e, P):
        sub = {m0: P["m0"], mw: P["mw"], Jw: P["Jw"], J0: P["J0"], l: P["l"], R: P["R"], c: P["c"]}
        return float(sp.N(e.subs(sub), 30))

    cases = []
    for P in PARAM_SETS:
        case = {"params": P,
                "b": [num(b[0], P), num(b[1], P)],
                "b_printed": num(b_printed_coef, P),
                "pairing_v10": num(pairing.subs({v1: 1, v2: 0}), P),
                "pairing_v01": num(pairing.subs({v1: 0, v2: 1}), P),
                "pairing_printed_v10": num(pairing_printed.subs({v1: 1, v2: 0}), P),
                "curvature_at_points": []}
        for pt in POINTS:
            sub = dict(zip(q, pt))
            case["curvature_at_points"].append(
                {"q": pt, "curv": [num(C12[a].subs(sub), P) for a in range(3)]})
        cases.append(case)

    return {
        "claims": ["e:b-rob", "sec5:robot-JK", "lem:b"],
        "conventions": "Curv(X,Y) = -A([hor X, hor Y]); [X,Y]^i = X^j d_j Y^i - Y^j d_j X^i; SE(2) acts on "
                       "the left; J(q,v).eta = mu(v, eta_Q(q)); b of e:AM (convention-free)",
        "closed_forms": {
            "b_coefficient": str(b_coef),
            "b_printed_coefficient": str(sp.factor(b_printed_coef)),
            "b_ratio_derived_over_printed": str(ratio_b),
            "pairing": str(pairing),
            "pairing_printed": str(sp.factor(pairing_printed)),
            "pairing_ratio_derived_over_printed": str(ratio_pair),
            "curvature_d_psi1_d_psi2": str(list(C12)),
            "mu0": str(mu0.tolist()),
            "beta": str(list(beta)),
        },
        "checks": {
            "xi_from_ker_A_equal_printed_e:xi_i": bool(xi_is_printed),
            "A_is_a_connection_A(zeta_eta)=eta": bool(A_is_connection),
            "mu0_constant_on_T2": bool(mu0_constant),
            "b_has_equal_components": bool(b_equal_components),
            "lem:b_mu0(b)=beta": bool(lem_b),
            "lem:b_fails_with_Curv=+A([hor,hor])": bool(not lem_b_other_convention),
            "T_pi_hor_is_identity": bool(Pi_is_projection),
        },
        "numbers": {"cases": cases},
        "notes": "b = b_coefficient (d_psi1 + d_psi2). The derived b and pairing are the printed ones times "
                 "the ratios above (-1: magnitude right, sign wrong). The pairing is independent of q.",
    }


if __name__ == "__main__":
    sys.exit(anchor_common.main(NAME, compute))

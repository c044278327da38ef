#!/usr/bin/python3
"""Symbolic anchor for the README's user example (examples/user_system.cpp).

The system: a particle in Q = R^3, q = (x, y, z), Euclidean metric mu = I, constraint
z' = c sinh(y) x' (D = ker A, A = dz - c sinh(y) dx), G = R acting by z-translations
(generator d_z).  Base M = R^2 with coordinates (x, y), neither periodic.

Input data only (as in the example file); everything else is derived here from the
definitions the library uses (mechanics/chaplygin.hpp, docs/conventions.md, CLAIMS.md):
  * hor d_x, hor d_y: the elements of ker A with base part e_i;  mu0 = H^T mu H;
  * Curv(X, Y) = -A([hor X, hor Y]);  J(v) = mu(v, d_z);
  * beta by e:beta2, beta_j = sum_a <J(hl u_a), Curv(hl d_j, hl u_a)> over a mu0-orthonormal
    frame (u_a), taken through sum_a u_a u_a^T = mu0^{-1} (the expression is quadratic in the frame);
  * b by the convention-free formula of e:AM, b = sum_a (nabla^{mu0}_{u_a} u_a - T pi Pi nabla^mu_{hl u_a} hl u_a),
    again through mu0^{-1} (the difference of the two connections on M is a tensor);
  * the preserved density WITHOUT beta: the reduced non-holonomic field X on TM from the
    Lagrange-d'Alembert equations with a multiplier (q'' = lambda A^T, A q' = 0), and N(y) = e^F
    solving div(N X) = 0 for the Liouville volume of mu0 (coefficient det mu0 on
    dx^dx'^dy^dy', docs/conventions.md), normalised N(0) = 1 as the library's line integral from 0;
    checked afterwards: dF = beta (prop:pm) and mu0 b = beta (lem:b);
  * the generator of constrained Brownian motion on Q in its frame-free form (prop:Gamma-nh,
    constrained_generator_hessian):  A f = 1/2 sum_i [Hess f(Pi e_i, Pi e_i) + df((D_{Pi e_i} Pi) e_i)]
    over the standard (mu-orthonormal) basis, Pi = I - A^T (A A^T)^{-1} A.  A x = A y = A z = 0 and
    A y^2 = 1: y is a standard Brownian motion (Levy) and E[q_t] = q_0 for every t.  On the base the
    same follows from 1/2 Delta^{mu0} + 1/2 b (e:AM): its action on y is 1/2 (Delta^{mu0} y + b^y) = 0,
    whereas with -b it would be Delta^{mu0} y = c^2 sinh(y) cosh(y) / (1 + c^2 sinh(y)^2).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor_common  # noqa: E402

NAME = "user_system"

PARAM_SETS = [{"c": 1.0}, {"c": 0.7}]
# base points (x, y) at which b and log N are compared with `user_system drift / measure`
POINTS = [[0.0, 1.0], [0.3, -1.5], [-1.0, 0.4]]
# start of the simulation and output times (examples/check_user_system.py)
START = [0.5, 1.0, -0.3]
TIMES = [0.5, 1.0]


def compute():
    import sympy as sp

    c = sp.Symbol("c", positive=True)
    x, y, z = sp.symbols("x y z", real=True)
    q = [x, y, z]
    n, m = 3, 2
    # --- input data -------------------------------------------------------
    mu = sp.eye(3)
    A = sp.Matrix([[-c * sp.sinh(y), 0, 1]])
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
    G = sp.simplify(mu0.inv())  # sum_a u_a u_a^T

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

    # Levi-Civita connections: nabla^mu on Q (flat: Christoffel symbols vanish), nabla^{mu0} on M.
    def christoffel(g, coords):
        gi = g.inv()
        d = len(coords)
        return [[[sp.simplify(sum(gi[a, l] * (sp.diff(g[l, j], coords[k]) + sp.diff(g[l, k], coords[j])
                                              - sp.diff(g[j, k], coords[l])) for l in range(d)) / 2)
                  for k in range(d)] for j in range(d)] for a in range(d)]

    base = [x, y]
    Gam0 = christoffel(mu0, base)
    # Pi v = H mu0^{-1} H^T mu v; T pi reads off the base part.
    b = sp.zeros(m, 1)
    for i in range(m):
        for j in range(m):
            nab0 = sp.Matrix([Gam0[a][i][j] for a in range(m)])  # nabla^{mu0}_{d_i} d_j
            nabQ = jac(H[:, j]) * H[:, i]  # nabla^mu_{hl d_i} hl d_j (mu flat)
            b += G[i, j] * (nab0 - G * (H.T * mu * nabQ))
    b = sp.simplify(b)
    lem_b = sp.simplify(mu0 * b - beta.T) == sp.zeros(m, 1)

    # Preserved density from the equations of motion (no beta): x'' = -lambda c sinh y, y'' = 0,
    # z'' = lambda, and d/dt (z' - c sinh(y) x') = 0.
    xd, yd, lam = sp.symbols("xd yd lam", real=True)
    f = c * sp.sinh(y)
    acc = sp.Matrix([-lam * f, 0, lam])
    lam_sol = sp.solve(sp.Eq(acc[2] - f * acc[0] - sp.diff(f, y) * yd * xd, 0), lam)[0]
    X = sp.Matrix([xd, yd, sp.simplify(acc[0].subs(lam, lam_sol)), 0])  # (x', y', x'', y'') on TM
    zc = [x, y, xd, yd]
    Ff = sp.Function("F")
    rho = mu0.det()  # Liouville coefficient on dx^dx'^dy^dy' (same orientation up to sign: a constant)
    div = sp.simplify(sum(sp.diff(rho * sp.exp(Ff(y)) * X[i], zc[i]) for i in range(4)) / (rho * sp.exp(Ff(y))))
    dF = sp.solve(div, sp.Derivative(Ff(y), y))[0]
    antiderivative = sp.integrate(dF, y)
    F = antiderivative - antiderivative.subs(y, 0)  # F(0) = 0
    div_zero = sp.simplify(div.subs(sp.Derivative(Ff(y), y), dF)) == 0
    logN = sp.simplify(-sp.log(1 + c**2 * sp.sinh(y) ** 2) / 2)
    # equal as functions: same derivative in y and the same value at y = 0
    logN_is_closed_form = (sp.simplify(sp.diff(F - logN, y)) == 0 and sp.simplify((F - logN).subs(y, 0)) == 0
                           and all(sp.diff(F, v) == 0 for v in (x, xd, yd)))
    dF_is_beta = beta[0, 0] == 0 and sp.simplify(dF - beta[0, 1]) == 0  # F = F(y), F' = dF

    # Generator of constrained Brownian motion on Q (frame-free form), mu = I.
    Pi = sp.simplify(sp.eye(3) - A.T * (A * A.T).inv() * A)

    def gen(fun):
        grad = sp.Matrix([sp.diff(fun, v) for v in q])
        hess = sp.hessian(fun, q)
        out = 0
        for i in range(n):
            e = sp.zeros(n, 1)
            e[i] = 1
            pe = Pi * e
            dPi = sum((sp.diff(Pi, q[k]) * pe[k] for k in range(n)), sp.zeros(n, n))
            out += (pe.T * hess * pe)[0, 0] + (grad.T * (dPi * e))[0, 0]
        return sp.simplify(out / 2)

    gen_q = [gen(v) for v in q]
    gen_y2 = gen(y**2)
    # and on the base: 1/2 Delta^{mu0} y + 1/2 b^y
    sq = sp.sqrt(mu0.det())
    lap_y = sp.simplify(sum(sp.diff(sq * G[i, 1], base[i]) for i in range(m)) / sq)
    base_gen_y = sp.simplify((lap_y + b[1]) / 2)

    def num(e, P, pt=None):
        sub = {c: sp.Float(P["c"], 30)}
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
        })
    return {
        "closed_forms": {
            "mu0": str(mu0.tolist()),
            "beta": str(beta.tolist()),
            "b": str(b.T.tolist()),
            "log_density": str(logN),
            "generator_on_q": str(gen_q),
            "generator_on_y2": str(gen_y2),
            "base_generator_on_y": str(base_gen_y),
            "laplacian_mu0_of_y": str(lap_y),
        },
        "numbers": {
            "param_sets": sets,
            "verdict": {"beta_closed": True, "beta_exact": True, "preserved_measure": True, "periods": []},
            "simulation": {"params": PARAM_SETS[0], "start": START, "times": TIMES,
                           "mean": [START for _ in TIMES]},
        },
        "checks": {
            "A_is_connection": A_is_connection,
            "lem_b": lem_b,
            "div_NX_zero": div_zero,
            "density_from_motion_is_closed_form": logN_is_closed_form,
            "dF_is_beta": dF_is_beta,
            "beta_closed": sp.simplify(sp.diff(beta[0, 1], x) - sp.diff(beta[0, 0], y)) == 0,
            "generator_kills_coordinates": all(g == 0 for g in gen_q),
            "y_is_brownian": sp.simplify(gen_y2 - 1) == 0,
            "base_generator_kills_y": base_gen_y == 0,
        },
        "notes": "E[q_t] = q_0 exactly (A q = 0); the measure verdict on R^2 (H^1 = 0): closed = exact = "
                 "preserved, N = (1 + c^2 sinh(y)^2)^(-1/2) relative to the Liouville volume of mu0.",
    }


if __name__ == "__main__":
    sys.exit(anchor_common.main(NAME, compute))

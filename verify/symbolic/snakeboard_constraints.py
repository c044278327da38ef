#!/usr/bin/python3
"""Symbolic anchor for the snakeboard's constraint forms (paper Section 5.3, claim e:sb_cbm).

Derived from the contact geometry only (the printed field s is NOT used to fix any sign):
the board's centre is (x, y), its heading theta, so its unit axis is e(theta) = (cos theta, sin theta).
The two axles sit on that axis at the signed positions d = -r and d = +r (the axles are 2r apart,
measured between their midpoints).  An axle at d turned by the steering angle alpha relative to the
board has its wheels rolling along n = (cos(theta+alpha), sin(theta+alpha)); rolling without lateral
sliding says that the velocity of the axle's midpoint p_d = (x, y) + d e(theta) has no component along
the wheel-lateral direction n_perp = (-sin(theta+alpha), cos(theta+alpha)):

    omega_{d,alpha} = n_perp . dp_d = -sin(theta+alpha) dx + cos(theta+alpha) dy + d cos(alpha) dtheta.

The paper's front angle is minus the back angle (alpha = +phi on one axle, -phi on the other).
The script matches the paper's omega_1 to one axle (it pins which axle carries +phi), derives
omega_2 as the OTHER axle with the opposite steering angle, and only afterwards tests the printed
omega_2, the printed s, and the integrability of D (the s-test is a consequence, not an input).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor_common  # noqa: E402

NAME = "snakeboard_constraints"
POINTS = [[0.4, 0.2, -0.3, 0.8, 1.1], [-0.9, 1.3, 0.5, -0.2, -2.4], [1.2, -0.7, 2.0, 1.0, 0.3]]
R_VALUES = [0.5, 0.37]


def compute():
    import sympy as sp

    phi, psi, x, y, th = sp.symbols("phi psi x y theta", real=True)
    r = sp.Symbol("r", positive=True)
    q = [phi, psi, x, y, th]
    t = sp.Symbol("t", real=True)

    def axle_form(d, alpha):
        # velocity of the axle midpoint along a curve q(t), then read off the coefficients of dq
        X, Y, TH = [sp.Function(nm)(t) for nm in ("X", "Y", "TH")]
        px = X + d * sp.cos(TH)
        py = Y + d * sp.sin(TH)
        lateral = (-sp.sin(TH + alpha) * sp.diff(px, t) + sp.cos(TH + alpha) * sp.diff(py, t))
        lateral = sp.expand(lateral)
        dX, dY, dTH = sp.symbols("dX dY dTH")
        lateral = lateral.subs({sp.diff(X, t): dX, sp.diff(Y, t): dY, sp.diff(TH, t): dTH})
        lateral = lateral.subs({TH: th, X: x, Y: y})
        coeffs = [0, 0, lateral.coeff(dX), lateral.coeff(dY), sp.simplify(sp.trigsimp(lateral.coeff(dTH)))]
        return sp.Matrix([coeffs])

    w1_printed = sp.Matrix([[0, 0, -sp.sin(th + phi), sp.cos(th + phi), -r * sp.cos(phi)]])
    w2_printed = sp.Matrix([[0, 0, -sp.sin(th - phi), sp.cos(th - phi), -r * sp.cos(phi)]])

    # which (axle position, steering sign) reproduces the printed omega_1?
    matches = []
    for d in (-r, r):
        for sgn in (1, -1):
            if sp.simplify(axle_form(d, sgn * phi) - w1_printed) == sp.zeros(1, 5):
                matches.append((d, sgn))
    omega1_unique = len(matches) == 1
    d1, sgn1 = matches[0]
    w1 = axle_form(d1, sgn1 * phi)
    w2 = axle_form(-d1, -sgn1 * phi)  # the other axle, opposite steering angle
    dtheta_derived = sp.simplify(w2[4])
    dtheta_printed = w2_printed[4]
    ratio = sp.simplify(dtheta_derived / dtheta_printed)

    # consequences (not inputs): the printed s and the rank/integrability of D
    a = -r * (sp.cos(phi) * sp.cos(th - phi) + sp.cos(phi) * sp.cos(th + phi))
    b = -r * (sp.cos(phi) * sp.sin(th - phi) + sp.cos(phi) * sp.sin(th + phi))
    cc = sp.sin(2 * phi)
    s = sp.Matrix([0, 0, a, b, cc])
    s_in_ker_derived = sp.simplify((sp.Matrix.vstack(w1, w2) * s)) == sp.zeros(2, 1)
    s_in_ker_printed_w2 = sp.simplify((w2_printed * s)[0]) == 0

    # Frobenius: dω_k(X, Y) on D for k = 1, 2 (d without 1/2); D integrable iff all vanish.
    def d_form(w, X, Y):
        # dω(X, Y) = X ω(Y) − Y ω(X) − ω([X, Y]) for fields with coordinate components X, Y
        wY = (w * Y)[0]
        wX = (w * X)[0]
        br = Y.jacobian(q) * X - X.jacobian(q) * Y
        return sp.simplify((sp.Matrix([wY]).jacobian(q) * X)[0] - (sp.Matrix([wX]).jacobian(q) * Y)[0]
                           - (w * br)[0])

    def basis_of_kernel(W):
        # D = ker W: d_phi, d_psi and the (x, y, theta)-kernel vector by cross product of the rows
        u = W[0, 2:5]
        v = W[1, 2:5]
        cr = u.cross(v)
        return [sp.Matrix([1, 0, 0, 0, 0]), sp.Matrix([0, 1, 0, 0, 0]),
                sp.Matrix([0, 0, cr[0], cr[1], cr[2]])]

    def frobenius_defect(W):
        B = basis_of_kernel(W)
        vals = []
        for k in range(2):
            for i in range(3):
                for j in range(i + 1, 3):
                    vals.append(sp.simplify(d_form(W[k, :], B[i], B[j])))
        return vals

    W_der = sp.Matrix.vstack(w1, w2)
    W_pr = sp.Matrix.vstack(w1_printed, w2_printed)
    frob_der = frobenius_defect(W_der)
    frob_pr = frobenius_defect(W_pr)

    numbers = {"forms_at_points": [], "frobenius_at_points": []}
    for rv in R_VALUES:
        for pt in POINTS:
            sub = dict(zip(q, pt))
            sub[r] = rv
            numbers["forms_at_points"].append({
                "r": rv, "q": pt,
                "omega1": [float(sp.N(e.subs(sub), 30)) for e in w1],
                "omega2": [float(sp.N(e.subs(sub), 30)) for e in w2],
                "omega2_printed": [float(sp.N(e.subs(sub), 30)) for e in w2_printed],
            })
            numbers["frobenius_at_points"].append({
                "r": rv, "q": pt,
                "derived_max_abs": max(abs(float(sp.N(e.subs(sub), 30))) for e in frob_der),
                "printed_max_abs": max(abs(float(sp.N(e.subs(sub), 30))) for e in frob_pr),
            })

    return {
        "claims": ["e:sb_cbm"],
        "conventions": "q = (phi, psi, x, y, theta); omega(X) = lateral velocity of an axle midpoint; "
                       "d without 1/2",
        "closed_forms": {
            "omega1_derived": str(list(w1)),
            "omega1_axle_position": str(d1),
            "omega1_steering_angle": str(sgn1 * phi),
            "omega2_derived": str(list(w2)),
            "omega2_dtheta_derived": str(dtheta_derived),
            "omega2_dtheta_printed": str(dtheta_printed),
            "omega2_dtheta_ratio_derived_over_printed": str(ratio),
            "frobenius_derived": str(frob_der),
            "frobenius_printed": str(frob_pr),
        },
        "checks": {
            "printed_omega1_is_exactly_one_axle": bool(omega1_unique),
            "printed_s_in_ker_of_derived_forms": bool(s_in_ker_derived),
            "printed_s_not_in_ker_printed_omega2": bool(not s_in_ker_printed_w2),
            "derived_D_not_integrable": any(sp.simplify(e) != 0 for e in frob_der),
            "printed_D_integrable": all(sp.simplify(e) == 0 for e in frob_pr),
        },
        "numbers": numbers,
        "notes": "The printed omega_1 is the back axle (d = -r) steered by +phi; the other axle (d = +r) "
                 "steered by -phi gives omega_2 = -sin(theta-phi) dx + cos(theta-phi) dy + r cos(phi) dtheta: "
                 "the printed '- r cos(phi) dtheta' has the wrong sign.  As consequences, the printed s lies "
                 "in the derived D, not in ker of the printed omega_2, and the printed forms give an "
                 "integrable D (the board could not move by gait).",
    }


if __name__ == "__main__":
    sys.exit(anchor_common.main(NAME, compute))

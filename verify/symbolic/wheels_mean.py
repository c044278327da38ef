#!/usr/bin/python3
"""Symbolic anchor for the noisy wheels (paper Section 5.2, claim e:A^u).

Model (Stratonovich), q = (psi1, psi2, x, y, theta), as in the paper after e:BM-wheels and in
mechanics/src/wheels.cpp:
    dq = -lambda(t) ((rho+c)/R xi1 + (rho-c)/R xi2) dt + sqrt(D1) xi1 o dW1 + sqrt(D2) xi2 o dW2,
    xi1 = (1, 0, -(R/2) cos th, -(R/2) sin th, -R/(2c)),  xi2 = (0, 1, -(R/2) cos th, -(R/2) sin th, R/(2c)),
    lambda = 2t on [0, t1), 2(t-T)/(t1-T) on [t1, T];  t1 = sqrt(pi/2), T = 3 pi/2 + t1,
    q0 = (0, 0, rho, 0, pi/2).
Derivation (all steps symbolic):
  1. Ito drift = X0 + 1/2 sum_k (D X_k) X_k.
  2. The theta-rows of X_k are constant and the theta-row of the drift is lambda(t): theta_t is Gaussian,
     mean thbar(t) = pi/2 + int_0^t lambda, variance sig2 t with sig2 = sum_k (X_k^theta)^2.
  3. The x, y rows of the Ito drift are rho lambda cos th + kappa sin th and rho lambda sin th - kappa cos th;
     kappa is read off and compared with the paper's kappa = (D2 - D1) R^2/(8c).
  4. E exp(i theta_s) = exp(i thbar(s) - sig2 s/2) from the Gaussian integral; the martingale parts have
     bounded integrands, so with z = x + i y:
         E z_t = z_0 + int_0^t (rho lambda(s) - i kappa) exp(-a s + i thbar(s)) ds,   a = sig2/2.
  5. Closed form: on each piece of lambda the exponent is quadratic in s; an antiderivative with erf of a
     complex argument is verified by differentiation, and compared with mpmath quadrature.
The paper's printed formulas for E[x_t], E[y_t] (both lines) are evaluated by quadrature at the same times.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor_common  # noqa: E402

NAME = "wheels_mean"
PAPER = {"rho": 1.0, "D1": 1.2, "D2": 0.8, "R": 0.3, "c": 0.1}
OTHER = {"rho": 0.7, "D1": 0.5, "D2": 0.9, "R": 0.25, "c": 0.15}
DPS = 30


def compute():
    import mpmath as mpm
    import sympy as sp

    mpm.mp.dps = DPS
    t, s, u = sp.symbols("t s u", real=True)
    rho, D1, D2, R, c = sp.symbols("rho D1 D2 R c", positive=True)
    psi1, psi2, x, y, th = sp.symbols("psi1 psi2 x y theta", real=True)
    lam = sp.Symbol("lambda", real=True)
    q = sp.Matrix([psi1, psi2, x, y, th])
    t1 = sp.sqrt(sp.pi / 2)
    T = 3 * sp.pi / 2 + t1

    xi1 = sp.Matrix([1, 0, -R / 2 * sp.cos(th), -R / 2 * sp.sin(th), -R / (2 * c)])
    xi2 = sp.Matrix([0, 1, -R / 2 * sp.cos(th), -R / 2 * sp.sin(th), R / (2 * c)])
    X0 = -lam * ((rho + c) / R * xi1 + (rho - c) / R * xi2)
    Xk = [sp.sqrt(D1) * xi1, sp.sqrt(D2) * xi2]

    # 1. Ito drift
    ito = X0 + sum((Xv.jacobian(q) * Xv for Xv in Xk), sp.zeros(5, 1)) / 2
    ito = sp.simplify(ito)
    # 2. theta
    theta_noise_constant = all(sp.diff(Xv[4], v) == 0 for Xv in Xk for v in q)
    theta_drift = sp.simplify(ito[4])
    sig2 = sp.simplify(sum(Xv[4] ** 2 for Xv in Xk))
    a = sig2 / 2
    lam1 = 2 * s
    lam2 = 2 * (s - T) / (t1 - T)
    thbar1 = sp.pi / 2 + sp.integrate(lam1, (s, 0, t))
    thbar2 = sp.simplify(thbar1.subs(t, t1) + sp.integrate(lam2, (s, t1, t)))
    thbar_printed1 = t**2 + sp.pi / 2
    thbar_printed2 = (t - T) ** 2 / (t1 - T) + 5 * sp.pi / 2
    thbar_is_printed = (sp.simplify(thbar1 - thbar_printed1) == 0
                        and sp.simplify(sp.expand(thbar2 - thbar_printed2)) == 0)
    # Dynkin with the printed minus sign, f = theta: E theta_t = theta_0 - int A^u theta
    Au_theta = theta_drift  # A^Q theta = 0 because the theta-rows of xi_k are constant
    dynkin_minus_theta = sp.pi / 2 - sp.integrate(Au_theta.subs(lam, lam1), (s, 0, t))
    # 3. kappa
    kap = sp.Symbol("kappa", real=True)
    fx = sp.expand(sp.simplify(ito[2]))
    fy = sp.expand(sp.simplify(ito[3]))
    kappa_x = sp.simplify(fx.coeff(sp.sin(th)))
    kappa_y = sp.simplify(-fy.coeff(sp.cos(th)))
    kappa_paper = (D2 - D1) * R**2 / (8 * c)
    x_row_form = sp.simplify(fx - (rho * lam * sp.cos(th) + kappa_paper * sp.sin(th))) == 0
    y_row_form = sp.simplify(fy - (rho * lam * sp.sin(th) - kappa_paper * sp.cos(th))) == 0
    kappa_is_paper = sp.simplify(kappa_x - kappa_paper) == 0 and sp.simplify(kappa_y - kappa_paper) == 0
    # 4. Gaussian characteristic function: E exp(i (m + sqrt(v) Z)) with Z ~ N(0, 1)
    m_, v_ = sp.symbols("m v", positive=True)
    zz = sp.Symbol("z", real=True)
    charf = sp.simplify(sp.integrate(sp.exp(sp.I * sp.sqrt(v_) * zz - zz**2 / 2), (zz, -sp.oo, sp.oo))
                        / sp.sqrt(2 * sp.pi))
    charf_ok = sp.simplify(charf - sp.exp(-v_ / 2)) == 0

    # 5. closed form on a piece: int (c1 s + c0) exp(p s^2 + qq s + r0) ds
    p_, qq_, c1_, c0_, r0_ = sp.symbols("p qq c1 c0 r0")
    w_ = sp.sqrt(-p_)
    F0 = sp.sqrt(sp.pi) / (2 * w_) * sp.exp(-qq_**2 / (4 * p_)) * sp.erf(w_ * s - qq_ / (2 * w_))
    F1 = (sp.exp(p_ * s**2 + qq_ * s) - qq_ * F0) / (2 * p_)
    Fpiece = sp.exp(r0_) * (c1_ * F1 + c0_ * F0)
    antideriv_ok = sp.simplify(sp.diff(Fpiece, s) - (c1_ * s + c0_) * sp.exp(p_ * s**2 + qq_ * s + r0_)) == 0

    def piece_coeffs(lam_p, thbar_p):
        expo = sp.expand(-a * s + sp.I * thbar_p.subs(t, s))
        P = sp.Poly(expo, s)
        cs = P.all_coeffs()  # [p, q, r0]
        L = sp.Poly(sp.expand(rho * lam_p - sp.I * kappa_paper), s).all_coeffs()
        return {p_: cs[0], qq_: cs[1], r0_: cs[2], c1_: L[0], c0_: L[1]}

    k1 = piece_coeffs(lam1, thbar1)
    k2 = piece_coeffs(lam2, thbar2)
    G1 = Fpiece.subs(k1)
    G2 = Fpiece.subs(k2)
    # E z_t = rho + [G1]_0^{min(t,t1)} + [G2]_{t1}^{t} (the latter for t > t1)
    Ez_early = rho + G1.subs(s, t) - G1.subs(s, 0)
    Ez_late = rho + G1.subs(s, t1) - G1.subs(s, 0) + G2.subs(s, t) - G2.subs(s, t1)

    # --- numerics ---------------------------------------------------------
    t1n = mpm.sqrt(mpm.pi / 2)
    Tn = 3 * mpm.pi / 2 + t1n

    def lam_n(v):
        return 2 * v if v < t1n else 2 * (v - Tn) / (t1n - Tn)

    def thbar_n(v):
        return v**2 + mpm.pi / 2 if v < t1n else (v - Tn) ** 2 / (t1n - Tn) + 5 * mpm.pi / 2

    def quad_pieces(f, tv):
        if tv <= t1n:
            return mpm.quad(f, [0, tv])
        return mpm.quad(f, [0, t1n]) + mpm.quad(f, [t1n, tv])

    def evaluate(P, times):
        # exact decimal values on both routes (sympy Rational, mpmath mpf from the same string)
        sub = {sym: sp.Rational(repr(P[k])) for sym, k in ((rho, "rho"), (D1, "D1"), (D2, "D2"), (R, "R"), (c, "c"))}
        rr, d1, d2, RR, cc = [mpm.mpf(repr(P[k])) for k in ("rho", "D1", "D2", "R", "c")]
        an = (d1 + d2) * RR**2 / (8 * cc**2)
        kn = (d2 - d1) * RR**2 / (8 * cc)
        fe = sp.lambdify(t, Ez_early.subs(sub), modules="mpmath")
        fl = sp.lambdify(t, Ez_late.subs(sub), modules="mpmath")
        rows = []
        for tv in times:
            tv = mpm.mpf(tv)
            zc = fe(tv) if tv <= t1n else fl(tv)
            zq = rr + quad_pieces(lambda v: (rr * lam_n(v) - 1j * kn) * mpm.exp(-an * v + 1j * thbar_n(v)), tv)
            Ecos = lambda v: mpm.exp(-an * v) * mpm.cos(thbar_n(v))  # noqa: E731
            Esin = lambda v: mpm.exp(-an * v) * mpm.sin(thbar_n(v))  # noqa: E731
            # printed, first line (exact Gaussian moments E cos, E sin)
            p1x = quad_pieces(lambda v: kn * Ecos(v) + rr * lam_n(v) * Esin(v), tv)
            p1y = quad_pieces(lambda v: -kn * Esin(v) + rr * lam_n(v) * Ecos(v), tv)
            # printed, second line literally: the factor e^{kappa t} (outer t) and the noise-free theta(s)
            ekt = mpm.exp(kn * tv)
            p2x = ekt * quad_pieces(lambda v: kn * mpm.cos(thbar_n(v)) + rr * lam_n(v) * mpm.sin(thbar_n(v)), tv)
            p2y = ekt * quad_pieces(lambda v: -kn * mpm.sin(thbar_n(v)) + rr * lam_n(v) * mpm.cos(thbar_n(v)), tv)
            # the noise-free robot (D1 = D2 = 0): x = rho sin thbar, y = -rho cos thbar
            rows.append({
                "t": float(tv),
                "derived": [float(mpm.re(zc)), float(mpm.im(zc))],
                "derived_quadrature": [float(mpm.re(zq)), float(mpm.im(zq))],
                "closed_vs_quadrature": float(abs(zc - zq)),
                "printed_line1": [float(p1x), float(p1y)],
                "printed_line2": [float(p2x), float(p2y)],
                "noise_free": [float(rr * mpm.sin(thbar_n(tv))), float(-rr * mpm.cos(thbar_n(tv)))],
                "theta_mean": float(thbar_n(tv)),
                "theta_var": float(2 * an * tv),
            })
        return {"params": P, "kappa": float(kn), "a": float(an), "rows": rows}

    tn = float(t1n)
    Tf = float(Tn)
    times_paper = [0.25, 0.5, 1.0, tn, 1.5, 2.0, 3.0, 4.0, 5.0, Tf]
    times_other = [0.4, tn, 2.5, Tf]
    num_paper = evaluate(PAPER, times_paper)
    num_other = evaluate(OTHER, times_other)
    worst = max(r["closed_vs_quadrature"] for d in (num_paper, num_other) for r in d["rows"])

    # the print equals the derivation after adding x0 = rho and exchanging cos <-> sin in line 1
    Ec, Es = sp.symbols("Ec Es")  # stand-ins for E cos(theta_s), E sin(theta_s) under the integral
    derived_x = rho * lam * Ec + kappa_paper * Es
    derived_y = rho * lam * Es - kappa_paper * Ec
    printed_x = kappa_paper * Ec + rho * lam * Es
    printed_y = -kappa_paper * Es + rho * lam * Ec
    swap = {Ec: Es, Es: Ec}
    sw = (sp.simplify(printed_x.subs(swap, simultaneous=True) - derived_x) == 0
          and sp.simplify(printed_y.subs(swap, simultaneous=True) - derived_y) == 0)

    return {
        "claims": ["e:A^u"],
        "closed_forms": {
            "ito_drift": str(list(ito)),
            "theta_drift": str(theta_drift),
            "theta_variance_rate_sig2": str(sig2),
            "damping_a": str(sp.simplify(a)),
            "kappa": str(kappa_x),
            "kappa_paper": str(kappa_paper),
            "theta_mean_piece1": str(thbar1),
            "theta_mean_piece2": str(thbar2),
            "theta_mean_with_printed_dynkin_sign_piece1": str(dynkin_minus_theta),
            "gaussian_char_function_E_exp_i_sqrt_v_Z": str(charf),
            "mean_complex_integral": "E[x_t] + i E[y_t] = rho + Integral((rho*lambda(s) - I*kappa)*"
                                     "exp(-a*s + I*thbar(s)), (s, 0, t))",
            "antiderivative_piece": str(Fpiece),
            "mean_closed_form_t_le_t1": str(Ez_early),
            "mean_closed_form_t_ge_t1": str(Ez_late),
        },
        "checks": {
            "theta_noise_rows_constant": bool(theta_noise_constant),
            "theta_drift_is_lambda": bool(sp.simplify(theta_drift - lam) == 0),
            "theta_mean_equals_printed_theta(t)": bool(thbar_is_printed),
            "printed_dynkin_sign_contradicts_printed_theta(t)":
                bool(sp.simplify(dynkin_minus_theta - thbar_printed1) != 0),
            "kappa_equals_paper_kappa": bool(kappa_is_paper),
            "ito_x_row_is_rho_lambda_cos_plus_kappa_sin": bool(x_row_form),
            "ito_y_row_is_rho_lambda_sin_minus_kappa_cos": bool(y_row_form),
            "gaussian_char_function": bool(charf_ok),
            "antiderivative_by_differentiation": bool(antideriv_ok),
            "closed_form_equals_quadrature_1e-20": bool(worst < 1e-20),
            "printed_line1_is_derived_with_cos_sin_exchanged_and_x0_dropped": bool(sw),
        },
        "numbers": {"paper_data": num_paper, "other_data": num_other,
                    "t1": tn, "T": Tf},
        "notes": "Derived: E[x_t] = rho + int_0^t e^{-a s}(rho lambda(s) cos thbar(s) + kappa sin thbar(s)) ds, "
                 "E[y_t] = int_0^t e^{-a s}(rho lambda(s) sin thbar(s) - kappa cos thbar(s)) ds, "
                 "a = (D1+D2) R^2/(8 c^2), kappa = (D2-D1) R^2/(8c), thbar the printed theta(t). "
                 "Printed line 1 exchanges cos and sin and omits x0 = rho; printed line 2 replaces "
                 "E cos theta_s = e^{-a s} cos thbar(s) by e^{kappa t} cos thbar(s). "
                 "closed_vs_quadrature: |closed form - mpmath quadrature| at 30 digits.",
    }


if __name__ == "__main__":
    sys.exit(anchor_common.main(NAME, compute))

#!/usr/bin/python3
"""ctest `user_system`: run examples/user_system.cpp's program (nhdiff::cli::run around a
user-defined Chaplygin system) and compare its measure verdict and density, its drift b and a
simulation mean with the SymPy derivation verify/symbolic/out/user_system.json
(verify/symbolic/user_system.py).  Standard library only.

usage: check_user_system.py USER_SYSTEM_BINARY EXPECTED_JSON [README.md EXAMPLE_SOURCE]
(with the last two: the README shows the example file verbatim)

Tolerances.
  * b and log N: b comes from AD of the system's data (exact up to rounding, O(10^2) flops on
    O(1) numbers: ~1e-14); log N from 20-point Gauss-Legendre line integration of the analytic beta
    over segments of length <= 1.5 (error far below 1e-14).  Allowed: 1e-10 absolute + relative,
    a margin of 10^4 over both.
  * the simulation: E[q_t] = q_0 exactly, and for this system the Euler-Heun scheme keeps it exactly
    too (drift X_0 = 0; the y-increment is the Brownian increment dW^2; the x- and z-increments are
    (function of dW^2) * dW^1 with dW^1 independent, mean 0): no bias, only Monte Carlo error.  Each
    of the 6 means (3 coordinates x 2 times) must lie within 4 standard errors (two-sided false alarm
    6.3e-5 each, 4e-4 for the six; the seed is fixed, so the run is deterministic).
  * power: with b of the wrong sign the base generator's y-drift would be Delta^{mu0} y
    = c^2 sinh y cosh y / (1 + c^2 sinh^2 y) = tanh(y) at c = 1, so E[y_1] - y_0 = 0.76 from y_0 = 1;
    without the b term (drift tanh(y)/2) 0.36 (both from an Euler Monte Carlo, 1e5 paths, dt = 1e-3,
    stderr 0.003).  The standard error of E[y_1] with 10000 paths is 1/sqrt(10000) = 0.01: both
    alternatives are rejected by > 35 standard errors.
"""
import json
import math
import subprocess
import sys

TOL = 1e-10
K_SE = 4.0
PATHS = 10000
STEPS = 20


def run(binary, *args):
    out = subprocess.run([binary, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def close(a, b):
    return math.isfinite(a) and math.isfinite(b) and abs(a - b) <= TOL * (1.0 + abs(b))


def main():
    binary, expected_path = sys.argv[1], sys.argv[2]
    with open(expected_path) as f:
        exp = json.load(f)["numbers"]
    errors = []
    if len(sys.argv) > 4:
        with open(sys.argv[3]) as f, open(sys.argv[4]) as g:
            if "```cpp\n" + g.read() + "```\n" not in f.read():
                errors.append("README.md does not show %s verbatim" % sys.argv[4])
    systems = run(binary, "systems", "--json")["systems"]
    mine = [s for s in systems if s["name"] == "sinh_particle"]
    if len(mine) != 1:
        errors.append("systems --json does not list sinh_particle exactly once")
    elif mine[0]["capabilities"] != ["drift", "measure", "simulate"]:
        errors.append("capabilities %r" % mine[0]["capabilities"])
    elif not any(s["name"] == "robot" for s in systems):
        errors.append("the built-in systems are missing")

    for ps in exp["param_sets"]:
        par = ["--param", "c=%r" % ps["params"]["c"]]
        at = []
        for pt in ps["points"]:
            at += ["--at", "x=%r" % pt[0], "y=%r" % pt[1]]
        meas = run(binary, "measure", "sinh_particle", *par, *at, "--json")
        for k, v in exp["verdict"].items():
            if meas[k] != v:
                errors.append("c=%r: measure %s = %r, expected %r" % (ps["params"]["c"], k, meas[k], v))
        logn = meas["log_density"] or []
        if len(logn) != len(ps["log_density"]):
            errors.append("c=%r: %d log densities" % (ps["params"]["c"], len(logn)))
        for got, want in zip(logn, ps["log_density"]):
            if not close(got, want):
                errors.append("c=%r: log N %r, expected %r" % (ps["params"]["c"], got, want))
        for pt, want in zip(ps["points"], ps["b"]):
            d = run(binary, "drift", "sinh_particle", *par, "--at", "x=%r" % pt[0], "y=%r" % pt[1], "--json")
            for key in ("b", "b_from_beta"):
                if len(d[key]) != 2 or not all(close(g, w) for g, w in zip(d[key], want)):
                    errors.append("c=%r at %r: %s = %r, expected %r" % (ps["params"]["c"], pt, key, d[key], want))
        print("c=%r: verdict, log N at %d points and b agree with SymPy" % (ps["params"]["c"], len(ps["points"])))

    # Bad input: one line on stderr naming the parameter or coordinate, exit status 2.
    for args, word in ((["measure", "sinh_particle", "--param", "c=nan"], "--param c"),
                       (["drift", "sinh_particle", "--param", "d=1"], "'d'"),
                       (["simulate", "sinh_particle", "--start", "w=1", "--paths", "10"], "'w'")):
        p = subprocess.run([binary, *args], capture_output=True, text=True)
        if p.returncode != 2 or word not in p.stderr or p.stderr.count("\n") != 1:
            errors.append("%s: exit %d, stderr %r (expected 2, one line naming %s)"
                          % (" ".join(args), p.returncode, p.stderr, word))

    # The general claims on the user's system (verify --system) run on sinh_particle at c = 0.5
    # (its group R is abelian; its base R^2) and are confirmed; thm:main needs the base T^2 and
    # does not apply, nor does e:Z (about the snakeboard); prop:Gamma-nh holds for every
    # Chaplygin system but its check does not take a system yet (pending).  The claims' own
    # tolerances and powers decide.
    general = ("sec2:mu0-isometry", "e:JK", "lem:div", "e:beta2", "e:N1", "prop:comp", "e:AM",
               "lem:b", "prop:pm")
    v = run(binary, "verify", "--system", "sinh_particle", "--param", "c=0.5", "--quick", "--json",
            "--filter", "^(%s|e:Z|thm:main|prop:Gamma-nh)$" % "|".join(general))
    rows = {c["id"]: c for c in v["claims"]}
    if v.get("system") != "sinh_particle":
        errors.append("verify --system: system field %r" % v.get("system"))
    for cid in general:
        c = rows.get(cid, {})
        if c.get("verdict") != "confirmed" or c.get("applies") is not True or \
                "1 system (sinh_particle)" not in c.get("detail", ""):
            errors.append("verify --system: %s verdict %r applies %r" % (cid, c.get("verdict"), c.get("applies")))
    if "verdict: preserved measure" not in rows.get("prop:pm", {}).get("detail", ""):
        errors.append("verify --system: prop:pm should find the preserved measure")
    for cid, word in (("e:Z", ""), ("thm:main", "T^2")):
        c = rows.get(cid, {})
        if c.get("applies") is not False or word not in (c.get("reason") or "") or not c.get("reason"):
            errors.append("verify --system: %s should not apply, with a reason naming %r" % (cid, word))
    if rows.get("prop:Gamma-nh", {}).get("verdict") != "pending":
        errors.append("verify --system: prop:Gamma-nh should be pending on a given system")
    print("verify --system sinh_particle: %d general claims confirmed; thm:main and e:Z not "
          "applicable" % len(general))

    sim = exp["simulation"]
    start = ["--start"] + ["%s=%r" % (n, v) for n, v in zip(("x", "y", "z"), sim["start"])]
    r = run(binary, "simulate", "sinh_particle", "--param", "c=%r" % sim["params"]["c"], *start,
            "--paths", str(PATHS), "--steps", str(STEPS), "--seed", "7",
            "--times", ",".join("%r" % t for t in sim["times"]), "--json")
    if r["coords"] != ["x", "y", "z"] or r["times"] != sim["times"]:
        errors.append("simulate: coords %r times %r" % (r["coords"], r["times"]))
    for i, t in enumerate(sim["times"]):
        for j, name in enumerate(r["coords"]):
            m, se, want = r["mean"][i][j], r["stderr"][i][j], sim["mean"][i][j]
            ok = math.isfinite(m) and math.isfinite(se) and se > 0 and abs(m - want) <= K_SE * se
            print("  E[%s_%g] = %.5f +- %.5f (exact %g)%s" % (name, t, m, se, want, "" if ok else "  FAIL"))
            if not ok:
                errors.append("simulate: E[%s_%g] = %r +- %r, exact %r" % (name, t, m, se, want))
    if errors:
        print("MISMATCH:\n  " + "\n  ".join(errors))
        return 1
    print("user_system: verdict, density, drift and simulation agree with verify/symbolic/out/user_system.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())

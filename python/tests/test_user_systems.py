"""Systems from outside the library in Python (issue 23 items 1 and 2).

Run by ctest (python:user-systems) with:
  NHDIFF_SINH_MODULE   examples/user_system.cpp built as a system module
  NHDIFF_SINH_PROGRAM  the same object file linked as the cli::run program
  NHDIFF_BAD_ABI_MODULE a module whose ABI tag is not this build's
  NHDIFF_CMAKE_DIR     the nhdiff package installed into the build tree
  NHDIFF_CACHE_DIR     where nhdiff.chaplygin_system caches what it compiles
Two systems are generated and compiled once (then cached): the particle of
examples/user_system.cpp and the paper's robot (Section 5.1), whose verdict
is "no preserved measure".
"""
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import nhdiff

MODULE = os.environ.get("NHDIFF_SINH_MODULE")
PROGRAM = os.environ.get("NHDIFF_SINH_PROGRAM")
BAD = os.environ.get("NHDIFF_BAD_ABI_MODULE")
HERE = os.path.dirname(os.path.abspath(__file__))

pytestmark = pytest.mark.skipif(not (MODULE and PROGRAM and BAD),
                                reason="run by ctest python:user-systems (module paths in env)")

# Relative agreement of two compilations of the same formulas (the hand-written
# C++ and the generated one, whose expression trees differ: -c*sinh(y) against
# -(c*sinh(y))): a few roundings of the AD passes, far below 1e-13 (issue 23).
REL = 1e-13


def run(program, *args):
    out = subprocess.run([program, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def close(a, b, rel=REL):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(b))
    scale = max(1.0, float(np.max(np.abs(b))))
    assert float(np.max(np.abs(a - b))) <= rel * scale, (a, b)


def same_bits(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape and a.tobytes() == b.tobytes(), (a, b)


# ---- a compiled module (item 2) ----------------------------------------------

def test_module_loads_and_lists_its_system():
    assert nhdiff.load_systems(MODULE) == ["sinh_particle"]
    assert nhdiff.load_systems(MODULE) == ["sinh_particle"]  # again: the same names
    entry = [s for s in nhdiff.systems() if s["name"] == "sinh_particle"]
    assert len(entry) == 1
    assert entry[0]["module"] == MODULE
    assert entry[0]["capabilities"] == ["drift", "measure", "simulate"]
    assert entry[0]["model"] is True
    assert all(s["module"] is None for s in nhdiff.systems() if s["name"] == "robot")


POINTS = [[0.2, 0.9], [-1.1, -0.4], [0.0, 1.7]]


@pytest.mark.parametrize("c", [1.0, 0.7])
def test_module_numbers_are_the_programs_bitwise(c):
    nhdiff.load_systems(MODULE)
    s = nhdiff.system("sinh_particle", c=c)
    for x in POINTS:
        j = run(PROGRAM, "drift", "sinh_particle", "--param", "c=%r" % c,
                "--at", "x=%r" % x[0], "y=%r" % x[1], "--json")
        same_bits(s.drift(x), j["b"])
        same_bits(s.drift_from_beta(x), j["b_from_beta"])
        same_bits(s.reduced_metric(x), j["mu0"])
        same_bits(s.beta(x), j["beta"])
    m = s.measure(np.array(POINTS))
    j = run(PROGRAM, "measure", "sinh_particle", "--param", "c=%r" % c,
            *sum((["--at", "x=%r" % x[0], "y=%r" % x[1]] for x in POINTS), []), "--json")
    assert m["preserved_measure"] is True and j["preserved_measure"] is True
    same_bits(m["log_density"], j["log_density"])
    # The closed form of examples/user_system.cpp: log N = -1/2 log(1 + c^2 sinh^2 y).
    # log N is the line integral of beta by 20-point Gauss-Legendre
    # (line_integral_potential), exact to far below rounding for this analytic
    # integrand on segments of length < 2; 1e-12 covers the rounding of the
    # 20 AD evaluations of beta and their sum (|log N| < 1.2 here).
    close(m["log_density"], [-0.5 * math.log1p((c * math.sinh(x[1])) ** 2) for x in POINTS],
          1e-12)


def test_module_simulation_is_the_programs_bitwise():
    nhdiff.load_systems(MODULE)
    r = nhdiff.simulate("sinh_particle", paths=2000, steps=20, seed=5, times=[0.5, 1.0],
                        start={"y": 1.0}, c=0.7)
    j = run(PROGRAM, "simulate", "sinh_particle", "--param", "c=0.7", "--paths", "2000",
            "--steps", "20", "--seed", "5", "--times", "0.5,1", "--start", "y=1", "--json")
    same_bits(r.mean, j["mean"])
    same_bits(r.stderr, j["stderr"])


def test_module_errors_name_the_file_and_the_rule(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        nhdiff.load_systems(str(tmp_path / "missing.so"))
    with pytest.raises(ValueError, match="not an nhdiff system module"):
        nhdiff.load_systems(nhdiff.__file__)
    with pytest.raises(ValueError, match="another nhdiff ABI") as e:
        nhdiff.load_systems(BAD)
    assert "compiler of another build" in str(e.value)
    assert nhdiff.build_info()["abi"] in str(e.value)
    junk = tmp_path / "junk.so"
    junk.write_text("not a shared object")
    with pytest.raises(ValueError, match="cannot be loaded"):
        nhdiff.load_systems(str(junk))
    nhdiff.load_systems(MODULE)
    copy = tmp_path / "copy.so"
    shutil.copy(MODULE, copy)
    with pytest.raises(ValueError, match="already loaded from"):
        nhdiff.load_systems(str(copy))
    with pytest.raises(ValueError, match="loaded: sinh_particle"):
        nhdiff.system("no_such_system")


# ---- a system from SymPy (item 1) ----------------------------------------------

sp = pytest.importorskip("sympy")


def sinh_sympy(program=False):
    x, y, z, c = sp.symbols("x y z c")
    return nhdiff.chaplygin_system([x, y, z], sp.eye(3), sp.Matrix([[-c * sp.sinh(y), 0, 1]]),
                                   sp.Matrix([0, 0, 1]), params={"c": 1.0}, base="plane",
                                   name="sinh_sympy", program=program)


def test_sympy_system_agrees_with_the_hand_written_one():
    import nhdiff_sympy

    nhdiff.load_systems(MODULE)
    s0 = sinh_sympy(program=True)
    assert s0.name == "sinh_sympy" and s0.params == {"c": 1.0}
    for c in (1.0, 0.7):
        g = nhdiff.system("sinh_sympy", c=c)
        h = nhdiff.system("sinh_particle", c=c)
        X = np.array(POINTS)
        close(g.drift(X), h.drift(X))
        close(g.drift_from_beta(X), h.drift_from_beta(X))
        close(g.reduced_metric(X), h.reduced_metric(X))
        close(g.beta(X), h.beta(X))
        Q = np.array([[0.2, 0.9, 0.3], [-1.1, -0.4, 2.0]])
        close(g.metric(Q), h.metric(Q))
        close(g.christoffel(Q), h.christoffel(Q))
        mg, mh = g.measure(X), h.measure(X)
        assert mg["preserved_measure"] is True and mh["preserved_measure"] is True
        close(mg["log_density"], mh["log_density"])
    # The same generated type inside a cli::run program: bitwise the module's numbers.
    prog = nhdiff_sympy.generated("sinh_sympy")["program"]
    g = nhdiff.system("sinh_sympy", c=0.7)
    j = run(prog, "drift", "sinh_sympy", "--param", "c=0.7", "--at", "x=0.2", "y=0.9", "--json")
    same_bits(g.drift([0.2, 0.9]), j["b"])
    same_bits(g.beta([0.2, 0.9]), j["beta"])


def test_sympy_system_simulates_with_error_bars():
    """10^5 paths of constrained Brownian motion: y is a standard Brownian
    motion (examples/user_system.cpp), so E[y_t] = y_0 and Var y_t = t; the
    hand-written system gives the same law (same seed: the same normals)."""
    nhdiff.load_systems(MODULE)
    sinh_sympy()
    kw = dict(paths=100000, steps=8, seed=11, times=[0.5], start={"y": 1.0}, threads=2)
    g = nhdiff.simulate("sinh_sympy", **kw)
    h = nhdiff.simulate("sinh_particle", **kw)
    mean_y, se_y = g.mean[0][1], g.stderr[0][1]
    assert math.isfinite(mean_y) and 0 < se_y
    # se of the mean of y_0.5 is sqrt(0.5/1e5) = 2.2e-3; 4 se.
    assert abs(mean_y - 1.0) <= 4 * se_y
    assert abs(se_y - math.sqrt(0.5 / 1e5)) <= 0.02 * se_y  # se of an se: 1/sqrt(2M) = 0.2 %
    diff = np.abs(np.asarray(g.mean) - np.asarray(h.mean))
    assert np.all(diff <= 4 * np.hypot(g.stderr, h.stderr))
    # Same seed, same normals: the two compilations give the same paths up to
    # rounding (about 1e-16 per evaluation, 8 steps of a Lipschitz-O(1) map
    # on |q| < 10), so the means of 1e5 such paths agree to far below 1e-10:
    # the law check above is the weak statement, this the pathwise one.
    assert float(np.max(diff)) <= 1e-10, diff


def robot_description():
    """The two-wheeled robot of paper Section 5.1 as a user would write it:
    the metric and the constraint form of the symbolic anchor
    verify/symbolic/robot_chaplygin.py (its input data), the generators of
    the left SE(2) action (translations, the rotation about 0) and the
    library's default parameters."""
    sys.path.insert(0, os.path.join(HERE, "..", "..", "verify", "symbolic"))
    import robot_chaplygin

    _, q, mu, A = robot_chaplygin.input_data()
    x, y = q[2], q[3]
    Z = sp.Matrix([[0, 0, 0], [0, 0, 0], [1, 0, -y], [0, 1, x], [0, 0, 1]])
    params = {"m0": 1.0, "mw": 0.1, "Jw": 0.02, "J0": 0.3, "l": 0.1, "R": 0.3, "c": 0.2}
    return q, mu, A, Z, params


def test_sympy_robot_has_no_preserved_measure_as_the_built_in():
    coords, mu, A, Z, params = robot_description()
    g = nhdiff.chaplygin_system(coords, mu, A, Z, params=params, base="torus",
                                name="robot_sympy")
    r = nhdiff.system("robot")
    mg, mr = g.measure(), r.measure()
    assert mg["preserved_measure"] is False and mg["beta_closed"] is True
    assert mg["beta_exact"] is False
    # Both sides run the same quadrature and AD on the same formulas, compiled
    # twice (the generated expression trees differ from robot.hpp's): they
    # differ by rounding of the mu0 solve (condition < 1e2) and the 20-node
    # sums, below 1e-13; 1e-12 is that with tenfold room.
    close(mg["periods"], mr["periods"], 1e-12)
    assert min(abs(p) for p in mg["periods"]) > 1e-3  # the verdict's reason, not rounding
    X = np.array([[0.1, 0.2], [1.3, -2.0]])
    close(g.drift(X), r.drift(X), 1e-12)
    close(g.beta(X), r.beta(X), 1e-12)


def test_sympy_cache_is_reused(tmp_path):
    import nhdiff_sympy

    sinh_sympy()
    entry = nhdiff_sympy.generated("sinh_sympy")["directory"]
    stamp = os.stat(os.path.join(entry, "complete")).st_mtime_ns
    log = os.path.getsize(os.path.join(entry, "build.log"))
    sinh_sympy()
    assert os.stat(os.path.join(entry, "complete")).st_mtime_ns == stamp
    assert os.path.getsize(os.path.join(entry, "build.log")) == log  # nothing rebuilt


_CONCURRENT_CHILD = r"""
import json, sys
import sympy as sp
import nhdiff
x, y, z, c = sp.symbols("x y z c")
s = nhdiff.chaplygin_system([x, y, z], sp.eye(3), sp.Matrix([[-c * sp.sin(y) * y, 0, 1]]),
                            sp.Matrix([0, 0, 1]), params={"c": 0.8}, name="concurrent_particle")
print(json.dumps(s.drift([[0.1, 0.7], [0.0, -1.2]]).tolist()))
"""


def test_sympy_two_processes_compile_one_system_once(tmp_path):
    # Two processes ask at the same moment for a system nobody has compiled
    # (a fresh cache): one compiles under the lock, the other waits and loads
    # the same module.  Both get the same numbers; the cache holds one entry,
    # built once (one compile in its log).
    env = dict(os.environ, NHDIFF_CACHE_DIR=str(tmp_path))
    procs = [subprocess.Popen([sys.executable, "-c", _CONCURRENT_CHILD], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err
    assert outs[0][0] == outs[1][0]
    assert np.all(np.isfinite(np.array(json.loads(outs[0][0]))))
    entries = [d for d in os.listdir(tmp_path) if os.path.isdir(os.path.join(tmp_path, d))]
    assert len(entries) == 1, entries
    entry = os.path.join(tmp_path, entries[0])
    assert os.path.exists(os.path.join(entry, "complete"))
    with open(os.path.join(entry, "build.log")) as f:
        commands = [l for l in f if l.startswith("$ ")]
    assert sum(" --build " in l for l in commands) == 1, commands


def test_sympy_box_is_the_sampling_box_of_verify():
    # The declared box reaches the generated entry's BaseTopology (what
    # verify(system=...) samples from); a box that is not a positive finite
    # half-width is refused before any compile.
    import nhdiff_sympy

    x, y, z, c = sp.symbols("x y z c")
    args = ([x, y, z], sp.eye(3), sp.Matrix([[-c * sp.sinh(y), 0, 1]]), sp.Matrix([0, 0, 1]))
    _, src = nhdiff_sympy.generate_source(*args, params={"c": 1.0}, name="boxed", box=0.25)
    assert "BaseTopology{std::vector<double>{0.0, 0.0}, 0.25}" in src, src
    _, src1 = nhdiff_sympy.generate_source(*args, params={"c": 1.0}, name="boxed")
    assert src1 != src  # the box is part of the description (and of the cache key)
    for bad in (0.0, -1.0, float("nan"), "wide"):
        with pytest.raises(ValueError, match="box"):
            nhdiff_sympy.generate_source(*args, params={"c": 1.0}, name="boxed", box=bad)


def test_sympy_errors_name_the_expression(monkeypatch):
    x, y, z, c = sp.symbols("x y z c")
    Z = sp.Matrix([0, 0, 1])
    with pytest.raises(ValueError, match=r"connection\[0, 0\] = .*besselj"):
        nhdiff.chaplygin_system([x, y, z], sp.eye(3), [[sp.besselj(0, y), 0, 1]], Z)
    with pytest.raises(ValueError, match="symbol 'k'"):
        nhdiff.chaplygin_system([x, y, z], sp.eye(3), [[sp.Symbol("k") * y, 0, 1]], Z)
    with pytest.raises(ValueError, match="not symmetric"):
        nhdiff.chaplygin_system([x, y, z], sp.Matrix([[1, x, 0], [0, 1, 0], [0, 0, 1]]),
                                [[y, 0, 1]], Z)
    with pytest.raises(ValueError, match="shape 3x2"):
        nhdiff.chaplygin_system([x, y, z], sp.eye(3), [[y, 0, 1]], sp.zeros(3, 2))
    with pytest.raises(ValueError, match="base"):
        nhdiff.chaplygin_system([x, y, z], sp.eye(3), [[y, 0, 1]], Z, base="sphere")
    monkeypatch.setenv("NHDIFF_CMAKE_DIR", "/nonexistent")
    with pytest.raises(RuntimeError, match="NHDIFF_CMAKE_DIR"):
        nhdiff.chaplygin_system([x, y, z], sp.eye(3), [[y, 0, 1]], Z, name="never_built")

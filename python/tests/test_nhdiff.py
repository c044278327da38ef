"""Tests of the Python module against the command line it shares its code
with.  Run by ctest (python:pytest) with PYTHONPATH=build/python and
NHDIFF_BIN=<the built nhdiff program>.  Path counts are small: the whole
file runs in a few seconds."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import nhdiff

HERE = os.path.dirname(os.path.abspath(__file__))
BIN = os.environ.get("NHDIFF_BIN", os.path.join(HERE, "..", "..", "build", "nhdiff"))


def cli(*args):
    """Run the nhdiff program; JSON of its stdout."""
    out = subprocess.run([BIN, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def cli_error(*args):
    """Run the nhdiff program expecting a usage error; its one-line message."""
    out = subprocess.run([BIN, *args], capture_output=True, text=True)
    assert out.returncode == 2, out
    line = out.stderr.strip()
    assert line.startswith("nhdiff: ")
    return line[len("nhdiff: "):]


def same_bits(a, b):
    """Bitwise equality of float arrays (JSON numbers round-trip exactly:
    nlohmann::json prints the shortest representation that reads back)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


# ---- systems -----------------------------------------------------------------

def test_systems_are_those_of_the_command_line():
    ours = nhdiff.systems()
    theirs = cli("systems", "--json")["systems"]
    assert [s["name"] for s in ours] == [s["name"] for s in theirs]
    for a, b in zip(ours, theirs):
        a = dict(a)
        assert isinstance(a.pop("model"), bool)
        assert a.pop("module") is None  # built in, not loaded from a module
        assert a == b


def test_system_parameters_and_repr():
    s = nhdiff.system("robot", R=0.25)
    assert s.name == "robot"
    assert s.params["R"] == 0.25 and s.params["c"] == 0.2
    assert "drift" in s.capabilities and "simulate" in s.capabilities
    assert "R=0.25" in repr(s)


# ---- objects at points -------------------------------------------------------

def test_robot_drift_is_that_of_the_command_line():
    j = cli("drift", "robot", "--at", "psi1=0.1", "--at", "psi2=0.2", "--json")
    b = nhdiff.system("robot").drift([0.1, 0.2])
    assert b.shape == (2,)
    assert same_bits(b, j["b"])
    assert same_bits(nhdiff.system("robot").drift_from_beta([0.1, 0.2]), j["b_from_beta"])
    # Many points: one row per point, each as if given alone.
    pts = np.array([[0.1, 0.2], [0.0, 0.0], [1.3, -0.4]])
    many = nhdiff.system("robot").drift(pts)
    assert many.shape == (3, 2)
    assert same_bits(many[0], j["b"])
    assert same_bits(many[2], nhdiff.system("robot").drift(pts[2]))


def test_robot_drift_with_parameters_matches_the_command_line():
    j = cli("drift", "robot", "--param", "R=0.25", "--param", "l=0.15",
            "--at", "psi1=-0.7", "--at", "psi2=2.1", "--json")
    assert same_bits(nhdiff.system("robot", R=0.25, l=0.15).drift([-0.7, 2.1]), j["b"])


def test_rolling_disk_measure_verdict():
    j = cli("measure", "rolling_disk", "--at", "theta=0.3", "--at", "phi=1.0", "--json")
    r = nhdiff.system("rolling_disk").measure([0.3, 1.0])
    assert r["verdict"] == "preserved" and r["preserved_measure"] is True
    assert r["beta_closed"] is j["beta_closed"] and r["beta_exact"] is j["beta_exact"]
    assert r["preserved_measure"] == j["preserved_measure"]
    assert r["density"] == j["density"]
    assert same_bits(r["log_density"], j["log_density"][0])
    many = nhdiff.system("rolling_disk").measure(np.zeros((4, 2)))
    assert many["log_density"].shape == (4,)


def test_random_chaplygin_measure_is_not_preserved():
    r = nhdiff.system("random_chaplygin").measure()
    assert r["verdict"] == "not preserved" and r["beta_closed"] is False


def test_metrics_and_beta_are_consistent():
    s = nhdiff.system("robot")
    q = np.array([0.1, 0.2, 0.0, 0.0, 0.3])
    mu = s.metric(q)
    assert mu.shape == (5, 5)
    assert np.allclose(mu, mu.T, rtol=0, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(mu) > 0)
    assert s.metric(np.tile(q, (3, 1))).shape == (3, 5, 5)
    x = np.array([0.1, 0.2])
    mu0 = s.reduced_metric(x)
    beta = s.beta(x)
    assert mu0.shape == (2, 2) and beta.shape == (2,)
    # lem:b: b = μ0⁻¹β.  Both sides from the same model; a 2×2 solve of
    # entries of size ~1 agrees to a few ulp (condition number of μ0 < 10).
    assert np.allclose(np.linalg.solve(mu0, beta), s.drift_from_beta(x), rtol=1e-13, atol=1e-14)
    G = s.christoffel(q)
    assert G.shape == (5, 5, 5)
    assert np.allclose(G, np.swapaxes(G, 1, 2), rtol=0, atol=1e-14)  # torsion-free
    assert s.reduced_christoffel(np.zeros((2, 2))).shape == (2, 2, 2, 2)


# ---- errors ------------------------------------------------------------------

def test_unknown_system_message_is_that_of_the_command_line():
    msg = cli_error("drift", "nope")
    with pytest.raises(ValueError) as e:
        nhdiff.system("nope")
    assert str(e.value) == msg
    assert "unknown system 'nope'" in msg


def test_bad_parameter_messages():
    msg = cli_error("drift", "robot", "--param", "Q=1")
    with pytest.raises(ValueError) as e:
        nhdiff.system("robot", Q=1)
    assert str(e.value) == msg and "'Q'" in msg
    # A value breaking the system's own rule: the same one-line message.
    msg = cli_error("simulate", "robot", "--param", "R=-1", "--paths", "1")
    with pytest.raises(ValueError) as e:
        nhdiff.system("robot", R=-1)
    assert str(e.value) == msg and "R" in msg
    with pytest.raises(ValueError, match="--param R: 'x' is not a number"):
        nhdiff.system("robot", R="x")


def test_bad_shape_and_missing_capability_messages():
    s = nhdiff.system("robot")
    with pytest.raises(ValueError, match=r"x: expected shape \(2,\) or \(n, 2\), got \(3,\)"):
        s.drift([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"q: expected shape \(5,\)"):
        s.metric(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="non-finite"):
        s.drift([np.nan, 0.0])
    with pytest.raises(ValueError, match="snakeboard.*no drift"):
        nhdiff.system("snakeboard").drift([0.0, 0.0])
    with pytest.raises(ValueError, match="metric: system 'wheels'"):
        nhdiff.system("wheels").metric(np.zeros(5))


def test_simulate_argument_messages():
    with pytest.raises(ValueError, match=r"--paths: 0 is out of range \[1, "):
        nhdiff.simulate("wheels", paths=0)
    with pytest.raises(ValueError, match="--steps: expected an integer"):
        nhdiff.simulate("wheels", steps=1.5)
    with pytest.raises(ValueError, match="unknown coordinate 'q'"):
        nhdiff.simulate("wheels", paths=1, start={"q": 1.0})
    with pytest.raises(ValueError, match="--times"):
        nhdiff.simulate("wheels", paths=1, times=[100.0])
    with pytest.raises(ValueError, match="scheme"):
        nhdiff.simulate("wheels", paths=1, scheme="nope")
    with pytest.raises(ValueError, match="chaplygin_ball runs on a matrix Lie group"):
        nhdiff.simulate("chaplygin_ball", paths=1, scheme="euler-heun")


# ---- simulation --------------------------------------------------------------

CASES = [
    # (system, python keywords, the same as command-line options)
    ("wheels", dict(paths=300, steps=120, seed=7, threads=2, times=[1.0, 2.5], D1=0.3),
     ["--paths", "300", "--steps", "120", "--seed", "7", "--threads", "2", "--times", "1,2.5",
      "--param", "D1=0.3"]),
    ("robot", dict(paths=200, steps=50, t_end=0.7, start={"x": 0.5, "theta": 0.1}, scheme="euler-maruyama"),
     ["--paths", "200", "--steps", "50", "--t-end", "0.7", "--start", "x=0.5", "--start", "theta=0.1",
      "--scheme", "euler-maruyama"]),
    ("snakeboard", dict(paths=100, steps=200, seed=3, times=[0.5, 1.0]),
     ["--paths", "100", "--steps", "200", "--seed", "3", "--times", "0.5,1"]),
]


@pytest.mark.parametrize("name,kw,args", CASES, ids=[c[0] for c in CASES])
def test_simulate_is_bitwise_the_command_line(name, kw, args):
    r = nhdiff.simulate(name, **kw)
    j = cli("simulate", name, *args, "--json")
    assert r.system == j["system"] and r.scheme == j["scheme"] and r.coords == j["coords"]
    assert r.params == j["params"] and r.start == j["start"]
    assert r.paths == j["paths"] and r.steps == j["steps"] and r.seed == j["seed"]
    assert len(r.grid) - 1 == j["grid_steps"]
    for ours, key in [(r.times, "times"), (r.mean, "mean"), (r.stderr, "stderr"),
                      (r.exploded, "exploded"), (r.exploded_stderr, "exploded_stderr"),
                      ([r.t_end, r.dt], None)]:
        theirs = [j["t_end"], j["dt"]] if key is None else j[key]
        assert same_bits(ours, theirs), key
    assert list(r.survivors) == j["survivors"]


def test_simulate_with_a_system_object_is_the_same_run():
    a = nhdiff.simulate(nhdiff.system("wheels", D2=0.2), paths=64, steps=40)
    b = nhdiff.simulate("wheels", paths=64, steps=40, D2=0.2)
    assert same_bits(a.mean, b.mean) and same_bits(a.cov, b.cov)


def test_simulation_arrays_have_the_right_shapes_and_are_finite():
    r = nhdiff.simulate("wheels", paths=200, steps=60, times=[0.5, 1.0, 2.0])
    nt, d = 3, len(r.coords)
    assert r.coords == ["psi1", "psi2", "x", "y", "theta"]
    assert r.times.shape == (nt,) and r.mean.shape == (nt, d) and r.stderr.shape == (nt, d)
    assert r.cov.shape == (nt, d, d) and r.exploded.shape == (nt,)
    for a in (r.times, r.mean, r.stderr, r.cov, r.exploded):
        assert np.all(np.isfinite(a))
    # stderr is sqrt(diag cov / n) over the survivors (RunningStats).
    n = r.survivors[:, None].astype(float)
    diag = np.diagonal(r.cov, axis1=1, axis2=2)
    assert np.allclose(r.stderr, np.sqrt(diag / n), rtol=1e-12, atol=0)
    assert np.all(r.exploded == 0.0)


def test_ctrl_c_interrupts_a_simulation():
    # A run of minutes (10^7 paths × 1000 steps); SIGINT once it started
    # must end it with KeyboardInterrupt within a few seconds.
    code = ("import sys, nhdiff\n"
            "print('start', flush=True)\n"
            "try:\n"
            "    nhdiff.simulate('wheels', paths=10**7, steps=1000, threads=2)\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted', flush=True); sys.exit(3)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    assert p.stdout.readline().strip() == "start"
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, _ = p.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        raise
    assert p.returncode == 3 and "interrupted" in out
    assert time.monotonic() - t0 < 10


# ---- verify ------------------------------------------------------------------

def test_verify_records():
    recs = nhdiff.verify(filter="^prop:pm$", quick=True)
    assert len(recs) == 1
    r = recs[0]
    assert r["id"] == "prop:pm" and r["verdict"] in ("confirmed", "corrected")
    for k in ("residual", "tolerance", "stderr", "detail", "ref", "statement"):
        assert k in r
    assert r["residual"] <= r["tolerance"]
    with pytest.raises(ValueError, match="matches no claim id"):
        nhdiff.verify(filter="^no-such-claim$")


def test_verify_on_a_system():
    # The general claims on the built-in particle (as `nhdiff verify --system particle`):
    # lem:b and e:JK run on it and are decided by their own rule; e:Z does not apply;
    # the robot's group is not abelian, so e:JK does not apply to it, with the reason.
    recs = {r["id"]: r for r in nhdiff.verify(filter="^(lem:b|e:JK|e:Z)$", quick=True,
                                               system="particle", params={"a": 0.8})}
    assert recs["lem:b"]["verdict"] == "confirmed" and recs["lem:b"]["applies"] is True
    assert "1 system (particle)" in recs["lem:b"]["detail"]
    assert recs["e:JK"]["verdict"] == "confirmed" and recs["e:JK"]["system"] == "particle"
    assert recs["e:Z"]["applies"] is False and recs["e:Z"]["verdict"] is None
    assert "not a statement about every Chaplygin system" in recs["e:Z"]["reason"]
    robot = nhdiff.verify(filter="^e:JK$", quick=True, system="robot")[0]
    assert robot["applies"] is False and "not abelian" in robot["reason"]
    with pytest.raises(ValueError, match="no Chaplygin model"):
        nhdiff.verify(filter="^lem:b$", system="wheels")
    with pytest.raises(ValueError, match="system=NAME"):
        nhdiff.verify(filter="^lem:b$", params={"a": 1.0})


# ---- built-in metrics --------------------------------------------------------

def test_builtin_metrics_curvature():
    # Scalar curvature 2K: +2 on the unit sphere, −2 on the hyperbolic plane,
    # 0 in R^3; second derivatives by AD, so agreement to rounding (entries
    # of size ≤ 10 at these points: 1e-12 is ~10^3 ulp of slack).
    u = np.array([[0.3, -0.2], [1.5, 0.7]])
    assert np.allclose(nhdiff.metric("sphere").scalar_curvature(u), 2.0, rtol=0, atol=1e-12)
    h = nhdiff.metric("hyperbolic")
    assert np.allclose(h.scalar_curvature([0.1, 0.5]), -2.0, rtol=0, atol=1e-12)
    e = nhdiff.metric("euclidean", n=3)
    assert e.riemann(np.zeros(3)).shape == (3, 3, 3, 3)
    assert np.all(e.christoffel(np.ones((2, 3))) == 0.0)
    # Half-plane: Γ^x_xy = −1/y.
    assert abs(h.christoffel([0.0, 0.5])[0, 0, 1] + 2.0) < 1e-14
    with pytest.raises(ValueError, match="y > 0"):
        h.matrix([0.0, -1.0])
    with pytest.raises(ValueError, match="unknown metric 'torus'"):
        nhdiff.metric("torus")
    # The 2-dimensional charts refuse another n (it used to be ignored).
    for name in ("sphere", "hyperbolic"):
        with pytest.raises(ValueError, match=f"metric {name}: n = -1, but this chart is 2-dimensional"):
            nhdiff.metric(name, n=-1)
    with pytest.raises(ValueError, match="n must be"):
        nhdiff.metric("euclidean", n=0)


def test_numbers_follow_the_command_lines_rule():
    # One rule (numbers.hpp): non-finite parameters, points and times are
    # refused with the option named; counts outside their range too.
    with pytest.raises(ValueError, match="--param R: nan is not a finite number"):
        nhdiff.system("robot", R=float("nan"))
    s = nhdiff.system("robot")
    with pytest.raises(ValueError, match="x: point 0 has a non-finite coordinate"):
        s.drift([float("inf"), 0.0])
    with pytest.raises(ValueError, match=r"--threads: 0 is out of range \[1, 1024\]"):
        nhdiff.simulate("wheels", paths=8, steps=2, threads=0)
    with pytest.raises(ValueError, match=r"--steps: 2147483647 is out of range \[1, 100000000\]"):
        nhdiff.simulate("wheels", paths=8, steps=2147483647)
    with pytest.raises(ValueError, match="--t-end"):
        nhdiff.simulate("wheels", paths=8, steps=2, t_end=float("nan"))
    r = nhdiff.simulate("wheels", paths=100, steps=2, threads=16)
    assert 1 <= r.threads <= 2  # what ran: 100 paths are 2 blocks


def test_paths_sample():
    a = nhdiff.simulate("wheels", paths=150, steps=40, times=[0.5, 1.0], sample_paths=150)
    assert a.engine == "ensemble"  # sample paths are kept by the type-erased engine
    b = nhdiff.simulate("wheels", paths=150, steps=40, times=[0.5, 1.0], engine="ensemble")
    assert same_bits(a.mean, b.mean)  # keeping paths changes no statistic
    assert nhdiff.simulate("wheels", paths=150, steps=40).engine == "batch"
    with pytest.raises(ValueError, match="--engine batch: the batch kernels keep no sample paths"):
        nhdiff.simulate("wheels", paths=10, steps=4, sample_paths=2, engine="batch")
    k = a.paths_sample(150)
    assert k.shape == (150, 2, 5) and np.all(np.isfinite(k))
    # Their plain average is the engine's Welford mean: 150 terms of size
    # ≲ 10 summed in two orders, |Δ| ≲ 150 · 10 · 2.2e-16 ≈ 3e-13.
    assert np.allclose(k.mean(axis=0), a.mean, rtol=0, atol=1e-12)
    assert same_bits(a.paths_sample(3), k[:3])
    with pytest.raises(ValueError, match="paths_sample: k = 151"):
        a.paths_sample(151)


def test_the_gil_is_released_during_a_run():
    import threading
    done = threading.Event()
    ticks = []

    def run():
        nhdiff.simulate("wheels", paths=6000, steps=300, threads=1)  # ~1 s
        done.set()

    t = threading.Thread(target=run)
    t0 = time.monotonic()
    t.start()
    while not done.is_set():
        ticks.append(time.monotonic())
        time.sleep(0.002)
    t.join()
    elapsed = time.monotonic() - t0
    # With the GIL held for the run, this loop would stall for all of it;
    # released, it ticks every few ms (allow a 5x slack for a loaded machine).
    assert len(ticks) >= min(10, elapsed / 0.01)
    assert max(np.diff(ticks), default=0.0) < max(0.5, elapsed / 2)


# ---- the curvature pairing of `drift` (issue 23 item 3) -------------------------

@pytest.mark.parametrize("system,at", [
    ("robot", ["psi1=0.3", "psi2=-1.2"]),
    ("random_chaplygin", ["x1=0.4", "x2=2.1"]),
    ("particle", ["x=0.2", "y=0.7"]),
])
def test_drift_curvature_pairing_gives_beta(system, at):
    """beta_j = sum_ik (mu0^-1)^ik P_ijk (e:beta2 in a frame-free form): the
    pairing printed by `drift` against the beta printed beside it, computed
    by the library from the frame.  1e-12: a few roundings of an m x m
    inverse and sum at condition numbers below 1e2.  Kills a pairing with its
    slots exchanged (P_jik) or its curvature of the wrong sign."""
    j = cli("drift", system, "--at", *at, "--json")
    P = np.asarray(j["curvature_pairing"], dtype=float)
    mu0 = np.asarray(j["mu0"], dtype=float)
    beta = np.asarray(j["beta"], dtype=float)
    m = mu0.shape[0]
    assert P.shape == (m, m, m) and np.all(np.isfinite(P))
    # Antisymmetry: Curv(d_j, d_k) and Curv(d_k, d_j) come from one bracket
    # computed in two orders, equal up to a few roundings (1e-14 relative).
    assert np.max(np.abs(P + np.transpose(P, (0, 2, 1)))) <= 1e-14 * max(1.0, np.max(np.abs(P)))
    from_pairing = np.einsum("ik,ijk->j", np.linalg.inv(mu0), P)
    scale = max(1.0, float(np.max(np.abs(beta))))
    assert np.max(np.abs(from_pairing - beta)) <= 1e-12 * scale, (from_pairing, beta)
    assert np.max(np.abs(P)) > 1e-3  # not the trivial zero pairing
    assert j["points"][0]["curvature_pairing"] == j["curvature_pairing"]


def test_drift_curvature_pairing_is_null_without_a_global_model():
    j = cli("drift", "chaplygin_ball", "--at", "w=1", "x=0", "y=0", "z=0", "--json")
    assert j["curvature_pairing"] is None

"""Your own system from Python: SymPy in, verdict and mean paths out.

Run after building and installing nhdiff (README, section "Your own system
from Python"); from the build tree, point NHDIFF_CMAKE_DIR at an installed
copy of the package:

    PYTHONPATH=build/python /usr/bin/python3 examples/python_sympy_system.py particle.png

A particle in Q = R^3 with the Euclidean metric and the constraint
z' = c sinh(y) x' (the system of examples/user_system.cpp, not one of
nhdiff's), written as SymPy expressions.  nhdiff.chaplygin_system generates
the C++ system type, compiles it against the installed package (cached: the
second run loads it at once) and returns the same kind of System object as
nhdiff.system("robot").  The script prints μ0, β by both routes, b, the
measure verdict with log N, and writes a figure of the mean paths of 10^4
paths with their ±2 standard-error bands.  ctest runs it as
`python:sympy-walkthrough` (the description is the one the test suite
compiles, so the two share the cache entry).
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

import nhdiff  # noqa: E402

if len(sys.argv) != 2:
    sys.exit("usage: python_sympy_system.py OUTPUT.png")
png = sys.argv[1]

# %% The description: coordinates (base x, y first, then the fibre z), the
# metric, the connection A = dz - c sinh(y) dx (its kernel is the
# constraint), the generator d/dz of the translations, and the parameter c.
x, y, z, c = sp.symbols("x y z c")
s = nhdiff.chaplygin_system([x, y, z], sp.eye(3), sp.Matrix([[-c * sp.sinh(y), 0, 1]]),
                            sp.Matrix([0, 0, 1]), params={"c": 1.0}, base="plane",
                            name="sinh_sympy")
print(s, s.capabilities)

# %% Geometry at a base point: μ0 = (1 + c² sinh²y) dx² + dy², β by e:beta2
# and by e:beta1, and b (e:AM) with μ0⁻¹β (lem:b).
p = [0.3, 1.0]
print("mu0 =\n", s.reduced_metric(p))
print("beta (e:beta2) =", s.beta(p))
print("b =", s.drift(p), " mu0^-1 beta =", s.drift_from_beta(p))

# %% The verdict of prop:pm, with log N against the closed form
# -1/2 log(1 + c² sinh²y).
m = s.measure(np.array([p, [0.0, -0.5]]))
print(f"measure: {m['verdict']} ({m['density']})")
print("log N =", m["log_density"], " closed form:",
      [-0.5 * math.log1p(math.sinh(q) ** 2) for q in (p[1], -0.5)])
if not m["preserved_measure"]:
    sys.exit("expected a preserved measure for this system")

# %% Constrained Brownian motion from (0, 1, 0): y is a standard Brownian
# motion, so E[y_t] = 1; x and z spread.
times = np.linspace(0.05, 1.0, 20)
r = nhdiff.simulate("sinh_sympy", paths=10000, steps=100, times=times, seed=3, threads=2,
                    start={"y": 1.0})
print(r)
fig, ax = plt.subplots(figsize=(6, 4))
for i, name in enumerate(r.coords):
    ax.plot(times, r.mean[:, i], label=f"E[{name}(t)]")
    ax.fill_between(times, r.mean[:, i] - 2 * r.stderr[:, i], r.mean[:, i] + 2 * r.stderr[:, i],
                    alpha=0.3)
ax.set_xlabel("t")
ax.set_title("sinh particle from SymPy: mean paths, ±2 se (10^4 paths)")
ax.legend()
fig.tight_layout()
fig.savefig(png, dpi=100)
print("wrote", png)

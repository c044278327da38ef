"""nhdiff from Python: a notebook-style walk-through.

Run from the repository root after building (README, section "Python"):

    PYTHONPATH=build/python /usr/bin/python3 examples/python_walkthrough.py wheels.png

It prints the two-wheeled robot's drift and measure verdict, runs a small
noisy-wheels ensemble and writes a figure of the mean path with its ±2
standard-error band against the noiseless path to the PNG named on the
command line.  ctest runs it as `python:walkthrough` (a few seconds).
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import nhdiff  # noqa: E402

if len(sys.argv) != 2:
    sys.exit("usage: python_walkthrough.py OUTPUT.png")
png = sys.argv[1]

# %% The built-in systems and what each can do.
for s in nhdiff.systems():
    print(f"{s['name']:18s} {' '.join(s['capabilities'])}")

# %% The robot of Section 5.1: drift b of the reduced constrained Brownian
# motion (e:AM) at one base point and at a row of points (shape (n, 2)).
robot = nhdiff.system("robot")
print("\nrobot:", robot)
print("b at (psi1, psi2) = (0.1, 0.2):", robot.drift([0.1, 0.2]))
psi = np.linspace(0.0, 2 * np.pi, 5)
print("b along psi1 = psi2:\n", robot.drift(np.column_stack([psi, psi])))
print("mu0 at (0.1, 0.2):\n", robot.reduced_metric([0.1, 0.2]))

# %% Does the reduced flow preserve a measure (prop:pm)?
m = robot.measure([0.1, 0.2])
print(f"robot measure: {m['verdict']} ({m['density']})")
print("rolling disk measure:", nhdiff.system("rolling_disk").measure()["verdict"])

# %% The noisy wheels of Section 5.2: a small ensemble on a grid of times.
t_end = 3 * np.pi / 2 + np.sqrt(np.pi / 2)  # the system's default final time
times = np.linspace(t_end / 60, t_end, 60)
r = nhdiff.simulate("wheels", paths=2000, steps=600, times=times, seed=11, threads=2,
                    sample_paths=5)
print("\n", r)
ix, iy = r.coords.index("x"), r.coords.index("y")
print(f"E[x, y](T) = ({r.mean[-1, ix]:.4f} ± {r.stderr[-1, ix]:.4f}, "
      f"{r.mean[-1, iy]:.4f} ± {r.stderr[-1, iy]:.4f})")

# The noiseless path: one path with noise intensities 1e-14 (they must be
# positive); its deviation from the noise-free solution is of order
# sqrt(1e-14) = 1e-7, far below the line width.
d = nhdiff.simulate("wheels", paths=1, steps=600, times=times, D1=1e-14, D2=1e-14)

# %% Figure: left, the mean path in the plane with ±2 se error bars, the
# noiseless path and a few sample paths; right, x(t) and y(t) with their ±2 se bands.
fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.6))
x, y = r.mean[:, ix], r.mean[:, iy]
sx, sy = 2 * r.stderr[:, ix], 2 * r.stderr[:, iy]
for k, p in enumerate(r.paths_sample(5)):  # a few of the ensemble's own paths
    ax.plot(p[:, ix], p[:, iy], color="0.6", lw=0.5, label="sample paths" if k == 0 else None)
ax.plot(d.mean[:, ix], d.mean[:, iy], "k--", label="noiseless path")
ax.plot(x, y, "C0-", label=f"mean of {r.paths} noisy paths")
ax.errorbar(x[::4], y[::4], xerr=sx[::4], yerr=sy[::4], fmt="none", ecolor="C0", alpha=0.6,
            label="±2 se")
ax.plot([r.start["x"]], [r.start["y"]], "ko", ms=4, label="start")
ax.set_xlabel("x")
ax.set_ylabel("y")
ax.set_xlim(-1.6, 1.6)  # sample paths wander further; the view is the mean's
ax.set_ylim(-1.6, 1.6)
ax.set_aspect("equal")
ax.set_title("noisy wheels: mean vs noiseless path")
ax.legend(loc="best", fontsize=8)
for i, c, name in [(ix, "C0", "x"), (iy, "C1", "y")]:
    m, s2 = r.mean[:, i], 2 * r.stderr[:, i]
    bx.fill_between(r.times, m - s2, m + s2, color=c, alpha=0.3, lw=0)
    bx.plot(r.times, m, c + "-", label=f"E[{name}] ± 2 se")
    bx.plot(d.times, d.mean[:, i], c + "--", label=f"{name}, noiseless")
bx.set_xlabel("t")
bx.legend(loc="best", fontsize=8)
fig.tight_layout()
fig.savefig(png, dpi=110)
print("wrote", png)

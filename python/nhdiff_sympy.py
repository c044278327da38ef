"""nhdiff.chaplygin_system: a G-Chaplygin system from its SymPy description.

The description (coordinates, metric, connection, generators, parameters,
base topology) becomes the C++ system type of examples/user_system.cpp,
written out with the expressions as C++ templated on the scalar (so the
library's automatic differentiation runs through them), compiled against the
installed nhdiff CMake package with its exported flags into a system module
(nhdiff/mechanics/system_module.hpp, nhdiff_add_system_module), and loaded
with nhdiff.load_systems.  The result is the System that nhdiff.system(name)
returns, with every method of a built-in Chaplygin system.

Cache: one directory per description under $NHDIFF_CACHE_DIR, else
$XDG_CACHE_HOME/nhdiff, else ~/.cache/nhdiff, named by a hash of the
generated source, the library's ABI tag and the installed package's files.
A directory is complete once its file 'complete' exists; it is built under
an exclusive lock (fcntl.flock on '<hash>.lock'), so two processes asking
for the same system compile it once and never load a half-written module.

The package: $NHDIFF_CMAKE_DIR (the directory holding nhdiffConfig.cmake),
else the installed layout next to this file (<prefix>/lib/cmake/nhdiff for a
module in <prefix>/lib/python3.X/site-packages).

Everything needed comes from Debian: cmake, the C++ compiler the library was
built with (nhdiff.build_info()["cxx_compiler"]) and the -dev packages the
nhdiff package depends on.  A missing one is a one-line RuntimeError naming
it; an expression that cannot be generated is a ValueError naming it.
"""
import fcntl
import hashlib
import math
import os
import re
import shutil
import subprocess
import sys

import nhdiff

__all__ = ["chaplygin_system", "generate_source", "generated"]

# The functions the library's scalar types (double and the automatic-
# differentiation duals) provide, by SymPy class name → C++ name.
_FUNCTIONS = {
    "sin": "sin", "cos": "cos", "tan": "tan",
    "asin": "asin", "acos": "acos", "atan": "atan", "atan2": "atan2",
    "sinh": "sinh", "cosh": "cosh", "tanh": "tanh",
    "exp": "exp", "log": "log", "Abs": "abs",
}
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_generated = {}  # system name → paths of its cache entry (generated())


def _sympy():
    try:
        import sympy
    except ImportError:
        raise RuntimeError("nhdiff.chaplygin_system needs SymPy (Debian: python3-sympy)") from None
    return sympy


def _printer_class():
    sp = _sympy()
    from sympy.printing.cxx import CXX17CodePrinter

    class Printer(CXX17CodePrinter):
        """C++ for a scalar type S: unqualified functions (found for the
        duals by argument-dependent lookup), every number a double literal,
        small integer powers as products."""

        def __init__(self, names):
            super().__init__({"full_prec": True})
            self._ns = ""
            self._names = names

        def _print_Symbol(self, e):
            return self._names[e.name]

        def _print_Integer(self, e):
            return "%d.0" % int(e)

        def _print_Rational(self, e):
            return "(%d.0/%d.0)" % (e.p, e.q)

        def _print_Float(self, e):
            return repr(float(e))

        def _print_Half(self, e):
            return "0.5"

        def _print_NegativeOne(self, e):
            return "-1.0"

        def _print_One(self, e):
            return "1.0"

        def _print_Zero(self, e):
            return "0.0"

        def _print_Pi(self, e):
            return repr(math.pi)

        def _print_Exp1(self, e):
            return repr(math.e)

        def _print_Abs(self, e):
            return "abs(%s)" % self._print(e.args[0])

        def _print_Pow(self, e):
            b, x = e.base, e.exp
            base = "(%s)" % self._print(b)
            if x.is_Integer and 0 < abs(int(x)) <= 8:
                prod = "*".join([base] * abs(int(x)))
                return "(%s)" % prod if int(x) > 0 else "(1.0/(%s))" % prod
            if x == sp.S.Half:
                return "sqrt(%s)" % self._print(b)
            if x == -sp.S.Half:
                return "(1.0/sqrt(%s))" % self._print(b)
            return "pow(%s, %s)" % (self._print(b), self._print(x))

        def parenthesize(self, item, level, strict=False):
            # Every compound operand in parentheses: SymPy's own rule misses
            # the denominator of a negative product (-c*u/(1 + x**2) printed
            # as -c*u/1 + x**2 by SymPy 1.11).
            s = self._print(item)
            if item.is_Atom or isinstance(item, sp.Function):
                return s
            return "(%s)" % s

    return Printer


def _matrix(sp, what, m, rows, cols):
    try:
        M = sp.Matrix(m)
    except Exception as e:
        raise ValueError("nhdiff.chaplygin_system: %s is not a matrix (%s)" % (what, e)) from None
    if M.shape != (rows, cols):
        raise ValueError("nhdiff.chaplygin_system: %s has shape %dx%d, expected %dx%d"
                         % (what, M.shape[0], M.shape[1], rows, cols))
    return M


def _check_expression(sp, what, e, known):
    """The rules an entry must follow to become C++: only known symbols and
    supported functions."""
    for s in e.free_symbols:
        if s.name not in known:
            raise ValueError("nhdiff.chaplygin_system: %s = %s uses the symbol '%s', which is "
                             "neither a coordinate nor a parameter" % (what, e, s.name))
    for f in e.atoms(sp.Function):
        n = type(f).__name__
        if n not in _FUNCTIONS:
            raise ValueError("nhdiff.chaplygin_system: %s = %s: the function %s has no form in "
                             "nhdiff's scalar types (supported: %s, powers)"
                             % (what, e, n, ", ".join(sorted(_FUNCTIONS))))
    for cls in ("Piecewise", "Derivative", "Integral", "Sum", "Product", "Limit", "Order"):
        if e.has(getattr(sp, cls)):
            raise ValueError("nhdiff.chaplygin_system: %s = %s: %s has no C++ form here"
                             % (what, e, cls))
    if e.has(sp.I) or e.has(sp.zoo) or e.has(sp.oo) or e.has(sp.nan):
        raise ValueError("nhdiff.chaplygin_system: %s = %s is not a finite real expression"
                         % (what, e))


def _cxx_function(sp, printer, fname, M, what):
    """Body of `Mat<S> fname(const Vec<S>& q) const` for the matrix M."""
    rows, cols = M.shape
    entries = [(i, j, M[i, j]) for i in range(rows) for j in range(cols) if M[i, j] != 0]
    temps, reduced = sp.cse([e for (_, _, e) in entries],
                            symbols=sp.numbered_symbols("nhdiff_t"), optimizations=None)
    lines = []
    for t, e in temps:
        printer._names[t.name] = t.name
    for t, e in temps:
        lines.append("    const S %s = S(%s);" % (t.name, _print(printer, e, what)))
    lines.append("    Mat<S> r = Mat<S>::Zero(%d, %d);" % (rows, cols))
    for (i, j, e0), e in zip(entries, reduced):
        lines.append("    r(%d, %d) = S(%s);" % (i, j, _print(printer, e, "%s[%d, %d] = %s" % (what, i, j, e0))))
    lines.append("    return r;")
    text = "\n".join(lines)
    used = [f for f in sorted(set(_FUNCTIONS.values()) | {"pow", "sqrt"})
            if re.search(r"\b%s\(" % f, text)]
    using = "".join("    using std::%s;\n" % f for f in used)
    return ("  template <class S>\n  Mat<S> %s([[maybe_unused]] const Vec<S>& q) const {\n%s%s\n  }\n"
            % (fname, using, text))


def _print(printer, e, what):
    try:
        s = printer.doprint(e)
    except Exception as err:
        raise ValueError("nhdiff.chaplygin_system: %s cannot be written as C++ (%s)"
                         % (what, err)) from None
    if getattr(printer, "_not_supported", None):
        bad = ", ".join(str(x) for x in printer._not_supported)
        printer._not_supported.clear()
        raise ValueError("nhdiff.chaplygin_system: %s cannot be written as C++: %s"
                         % (what, bad))
    if "\n" in s or "//" in s:
        raise ValueError("nhdiff.chaplygin_system: %s cannot be written as one C++ expression" % what)
    return s


def _cxx_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _periods(base, m):
    if isinstance(base, str):
        if base == "plane":
            return [0.0] * m
        if base == "torus":
            return [2.0 * math.pi] * m
        raise ValueError("nhdiff.chaplygin_system: base = '%s': expected 'plane', 'torus' or "
                         "a list of %d periods (0 for a coordinate over R)" % (base, m))
    try:
        p = [float(v) for v in base]
    except (TypeError, ValueError):
        raise ValueError("nhdiff.chaplygin_system: base must be 'plane', 'torus' or a list of "
                         "numbers") from None
    if len(p) != m:
        raise ValueError("nhdiff.chaplygin_system: base lists %d periods for %d base "
                         "coordinates" % (len(p), m))
    for i, v in enumerate(p):
        if not math.isfinite(v) or v < 0:
            raise ValueError("nhdiff.chaplygin_system: base period %d is %r: must be finite "
                             "and >= 0 (0: a coordinate over R)" % (i, v))
    return p


def generate_source(coords, metric, connection, generators, params=None, base="plane",
                    name=None, description=None, group=None, box=1.0):
    """The C++ source of the system module (and of a cli::run program: the
    same file has a main).  Returns (name, source)."""
    sp = _sympy()
    params = dict(params or {})
    coords = list(coords)
    n = len(coords)
    if n < 2:
        raise ValueError("nhdiff.chaplygin_system: coords lists %d coordinates; a Chaplygin "
                         "system needs a base and a fibre" % n)
    names = [getattr(c, "name", None) for c in coords]
    for c, nm in zip(coords, names):
        if not isinstance(c, sp.Symbol):
            raise ValueError("nhdiff.chaplygin_system: coordinate %r is not a SymPy symbol" % (c,))
        if not _NAME.match(nm):
            raise ValueError("nhdiff.chaplygin_system: coordinate name '%s' must be an "
                             "identifier ([A-Za-z_][A-Za-z0-9_]*)" % nm)
    if len(set(names)) != n:
        raise ValueError("nhdiff.chaplygin_system: coordinate names repeat: %s" % names)
    try:
        k = sp.Matrix(connection).shape[0]
    except Exception as e:
        raise ValueError("nhdiff.chaplygin_system: connection is not a matrix (%s)" % e) from None
    if not 1 <= k < n:
        raise ValueError("nhdiff.chaplygin_system: connection has %d rows for %d coordinates: "
                         "expected 1 <= k < n (k = the dimension of the group)" % (k, n))
    A = _matrix(sp, "connection", connection, k, n)
    g = _matrix(sp, "metric", metric, n, n)
    Z = _matrix(sp, "generators", generators, n, k)
    m = n - k
    pnames = []
    for p, v in params.items():
        if not isinstance(p, str) or not _NAME.match(p):
            raise ValueError("nhdiff.chaplygin_system: parameter name %r must be an identifier "
                             "([A-Za-z_][A-Za-z0-9_]*)" % (p,))
        if p in names:
            raise ValueError("nhdiff.chaplygin_system: '%s' is both a coordinate and a "
                             "parameter" % p)
        try:
            fv = float(v)
        except (TypeError, ValueError):
            raise ValueError("nhdiff.chaplygin_system: parameter %s = %r: the default must be "
                             "a number" % (p, v)) from None
        if not math.isfinite(fv):
            raise ValueError("nhdiff.chaplygin_system: parameter %s = %r: the default must be "
                             "finite" % (p, v))
        pnames.append((p, fv))
    periods = _periods(base, m)
    try:
        box = float(box)
    except (TypeError, ValueError):
        raise ValueError("nhdiff.chaplygin_system: box = %r must be a number" % (box,)) from None
    if not (math.isfinite(box) and box > 0):
        raise ValueError("nhdiff.chaplygin_system: box = %r: the sampling half-width must be "
                         "positive and finite" % (box,))
    known = {nm: "q(%d)" % i for i, nm in enumerate(names)}
    known.update({p: "p_%s" % p for p, _ in pnames})
    for what, M in (("metric", g), ("connection", A), ("generators", Z)):
        for i in range(M.shape[0]):
            for j in range(M.shape[1]):
                M[i, j] = sp.sympify(M[i, j])
                _check_expression(sp, "%s[%d, %d]" % (what, i, j), M[i, j], known)
    for i in range(n):
        for j in range(i + 1, n):
            if sp.expand(g[i, j] - g[j, i]) != 0:
                raise ValueError("nhdiff.chaplygin_system: the metric is not symmetric: "
                                 "metric[%d, %d] = %s but metric[%d, %d] = %s"
                                 % (i, j, g[i, j], j, i, g[j, i]))
    Printer = _printer_class()
    body = []
    for fname, M, what in (("metric", g, "metric"), ("connection", A, "connection"),
                           ("generators", Z, "generators")):
        body.append(_cxx_function(sp, Printer(dict(known)), fname, M, what))
    key_text = repr((names, [str(e) for e in g], [str(e) for e in A], [str(e) for e in Z],
                     pnames, periods, box, description, group))
    if name is None:
        name = "sympy_" + hashlib.sha256(key_text.encode()).hexdigest()[:10]
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError("nhdiff.chaplygin_system: name %r must be an identifier "
                         "([A-Za-z_][A-Za-z0-9_]*)" % (name,))
    if description is None:
        description = "generated from SymPy (nhdiff.chaplygin_system): %d coordinates, " \
                      "group of dimension %d" % (n, k)
    if group is None:
        group = "dim %d" % k
    # SIMD lanes (the batch engine) need every function for simd::Batch and
    # its duals: abs branches on a value and xsimd's pow takes integer
    # exponents only, so a system using either runs on the type-erased engine.
    text = "".join(body)
    lanes = "false" if re.search(r"\b(abs|pow)\(", text) else "true"
    members = "".join("  double p_%s = %s;\n" % (p, repr(v)) for p, v in pnames)
    setters = "".join("        s.p_%s = p.at(%s);\n" % (p, _cxx_string(p)) for p, _ in pnames)
    plist = ", ".join("{%s, %s, %s}" % (_cxx_string(p), repr(v), _cxx_string("parameter " + p))
                      for p, v in pnames)
    clist = ", ".join(_cxx_string(c) for c in names)
    perl = ", ".join(repr(p) for p in periods)
    src = """// Generated by nhdiff.chaplygin_system (python/nhdiff_sympy.py) from a SymPy
// description; do not edit.  The system type of examples/user_system.cpp:
// metric, connection and generators templated on the scalar.
#include <cmath>
#include <nhdiff/cli/run.hpp>
#include <nhdiff/mechanics/system_info.hpp>
#include <nhdiff/mechanics/system_module.hpp>

namespace {{
using namespace nhdiff;

struct Generated {{
  static constexpr bool simd_lanes = {lanes};  // simulate on SIMD lanes (no abs, no general pow)
{members}  int dim_q() const {{ return {n}; }}
  int dim_base() const {{ return {m}; }}
  int dim_group() const {{ return {k}; }}
{body}}};

mechanics::SystemInfo generated_system() {{
  return mechanics::chaplygin_system_info(
      {{.name = {name},
       .description = {description},
       .params = {{{plist}}},
       .coords = {{{clist}}},
       .base = mechanics::BaseTopology{{std::vector<double>{{{perl}}}, {box!r}}},
       .group = {group}}},
      [](const mechanics::ParamMap& p) {{
        Generated s;
{setters}        return s;
      }});
}}
}}  // namespace

NHDIFF_SYSTEM_MODULE(generated_system());

int main(int argc, char** argv) {{ return cli::run(argc, argv, {{generated_system()}}); }}
""".format(members=members, lanes=lanes, n=n, m=m, k=k, body="".join(body), name=_cxx_string(name),
           description=_cxx_string(description), plist=plist, clist=clist, perl=perl, box=box,
           group=_cxx_string(group), setters=setters)
    return name, src


_CMAKE = """cmake_minimum_required(VERSION 3.20)
project(nhdiff_generated_system LANGUAGES CXX)
find_package(nhdiff REQUIRED CONFIG)
add_library(generated_objects OBJECT system.cpp)
target_link_libraries(generated_objects PRIVATE nhdiff::cli nhdiff::mechanics)
set_target_properties(generated_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
nhdiff_add_system_module(module $<TARGET_OBJECTS:generated_objects>)
add_executable(program $<TARGET_OBJECTS:generated_objects>)
target_link_libraries(program PRIVATE nhdiff::cli nhdiff::mechanics)
set_target_properties(program PROPERTIES EXCLUDE_FROM_ALL ON)
"""


def _cmake_dir():
    d = os.environ.get("NHDIFF_CMAKE_DIR")
    if d:
        if not os.path.isfile(os.path.join(d, "nhdiffConfig.cmake")):
            raise RuntimeError("nhdiff.chaplygin_system: NHDIFF_CMAKE_DIR=%s holds no "
                               "nhdiffConfig.cmake" % d)
        return os.path.abspath(d)
    here = os.path.dirname(os.path.abspath(nhdiff.__file__))
    d = os.path.normpath(os.path.join(here, "..", "..", "cmake", "nhdiff"))
    if os.path.isfile(os.path.join(d, "nhdiffConfig.cmake")):
        return d
    raise RuntimeError("nhdiff.chaplygin_system needs the installed nhdiff CMake package "
                       "(nhdiffConfig.cmake), not found at %s: install nhdiff (cmake --install) "
                       "or set NHDIFF_CMAKE_DIR" % d)


def _cache_root():
    d = os.environ.get("NHDIFF_CACHE_DIR")
    if not d:
        xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        d = os.path.join(xdg, "nhdiff")
    os.makedirs(d, exist_ok=True)
    return d


def _package_stamp(cmake_dir):
    """What identifies the installed package's contents: its CMake files and
    static libraries, by name, size and modification time."""
    files = []
    libdir = os.path.normpath(os.path.join(cmake_dir, "..", ".."))
    for d, pat in ((cmake_dir, r"\.cmake$"), (libdir, r"^libnhdiff_.*\.a$")):
        if os.path.isdir(d):
            for f in sorted(os.listdir(d)):
                if re.search(pat, f):
                    st = os.stat(os.path.join(d, f))
                    files.append("%s %d %d" % (f, st.st_size, st.st_mtime_ns))
    return "\n".join(files)


def _tool(name, hint):
    p = shutil.which(name) if not os.path.isabs(name) else (name if os.access(name, os.X_OK) else None)
    if not p:
        raise RuntimeError("nhdiff.chaplygin_system: %s not found (Debian package %s)" % (name, hint))
    return p


def _run(cmd, log, what):
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        with open(log) as f:
            text = f.read().splitlines()
        first = next((l for l in text if "Could not find" in l or "error:" in l
                      or "CMake Error" in l), text[-1] if text else "")
        raise RuntimeError("nhdiff.chaplygin_system: %s failed: %s (log: %s)"
                           % (what, first.strip(), log))


def _build(entry, src, cmake_dir, program):
    """Compile the module (and, with program, the cli::run program) in the
    cache directory `entry`, under the lock; 'complete' is written last."""
    cmake = _tool("cmake", "cmake")
    cxx = _tool(nhdiff.build_info()["cxx_compiler"], "g++")
    os.makedirs(entry, exist_ok=True)
    if os.path.exists(os.path.join(entry, "complete")) and (
            not program or os.path.exists(os.path.join(entry, "build", "program"))):
        return  # built by another process while this one waited for the lock
    targets = ["module"] + (["program"] if program else [])
    if not os.path.exists(os.path.join(entry, "complete")):
        for f in os.listdir(entry):  # a build that was interrupted: start over
            p = os.path.join(entry, f)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
        with open(os.path.join(entry, "system.cpp"), "w") as f:
            f.write(src)
        with open(os.path.join(entry, "CMakeLists.txt"), "w") as f:
            f.write(_CMAKE)
        cfg = [cmake, "-S", entry, "-B", os.path.join(entry, "build"), "-DCMAKE_BUILD_TYPE=Release",
               "-Dnhdiff_DIR=" + cmake_dir, "-DCMAKE_CXX_COMPILER=" + cxx]
        if shutil.which("ninja"):
            cfg += ["-G", "Ninja"]
        if shutil.which("ccache"):
            cfg += ["-DCMAKE_CXX_COMPILER_LAUNCHER=" + shutil.which("ccache")]
        _run(cfg, os.path.join(entry, "build.log"), "configuring against the nhdiff package at "
             + cmake_dir)
    _run([cmake, "--build", os.path.join(entry, "build"), "--target"] + targets,
         os.path.join(entry, "build.log"), "compiling the generated system")
    tmp = os.path.join(entry, "complete.tmp")
    with open(tmp, "w") as f:
        f.write("ok\n")
    os.replace(tmp, os.path.join(entry, "complete"))


def chaplygin_system(coords, metric, connection, generators, params=None, base="plane",
                     name=None, description=None, group=None, program=False, box=1.0):
    """A G-Chaplygin system from SymPy: coords (symbols of Q, the base's
    first), metric (n×n), connection (k×n, the rows of A; D = ker A),
    generators (n×k, the infinitesimal generators ξ_Q of a basis of the Lie
    algebra), params ({name: default}; symbols of these names may appear),
    base ('plane', 'torus' or one period per base coordinate, 0 for R),
    box (the half-width nhdiff.verify(system=...) samples non-periodic base
    and fibre coordinates from; default 1).
    Returns nhdiff.system(name) at the defaults; nhdiff.system(name, **p)
    for other values.  program=True also links the same object file into a
    cli::run program (generated(name)["program"])."""
    name, src = generate_source(coords, metric, connection, generators, params, base, name,
                                description, group, box)
    cmake_dir = _cmake_dir()
    info = nhdiff.build_info()
    key = hashlib.sha256("\n".join([src, _CMAKE, info["abi"], info["version"], cmake_dir,
                                    _package_stamp(cmake_dir)]).encode()).hexdigest()[:24]
    root = _cache_root()
    entry = os.path.join(root, key)
    module = os.path.join(entry, "build", "module.so")
    if not os.path.exists(os.path.join(entry, "complete")) or (
            program and not os.path.exists(os.path.join(entry, "build", "program"))):
        with open(os.path.join(root, key + ".lock"), "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                _build(entry, src, cmake_dir, program)
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)
    _generated[name] = {"module": module, "source": os.path.join(entry, "system.cpp"),
                        "program": os.path.join(entry, "build", "program"),
                        "directory": entry}
    nhdiff.load_systems(module)
    return nhdiff.system(name)


def generated(name):
    """Paths of the cache entry behind a system made by chaplygin_system in
    this process: module, source, program (with program=True), directory."""
    if name not in _generated:
        raise ValueError("nhdiff_sympy.generated: no system '%s' was generated in this process"
                         % name)
    return dict(_generated[name])


if __name__ == "__main__":  # python3 nhdiff_sympy.py: print the source of the README example
    sp = _sympy()
    x, y, z, c = sp.symbols("x y z c")
    print(generate_source([x, y, z], sp.eye(3), [[-c * sp.sinh(y), 0, 1]], [[0], [0], [1]],
                          {"c": 1.0}, "plane", "sinh_particle")[1], file=sys.stdout)

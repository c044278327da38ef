"""Shared driver of the symbolic anchors (verify/symbolic/*.py).

Each anchor script defines compute() -> dict with two parts:
  "closed_forms": {name: sympy expression as a string}
  "numbers":      nested dicts/lists of floats (values at fixed parameter sets)
plus free-form "notes".  Run as

  /usr/bin/python3 <script> --write   regenerate verify/symbolic/out/<name>.json
  /usr/bin/python3 <script> --check   recompute and compare with the committed JSON

--check exits 0 when closed forms are symbolically equal and every number
agrees to 1e-12 (relative, floor 1e-14 absolute: the values are evaluated
with mpmath at 30 digits, so agreement is limited only by the 17-digit
decimal representation in the JSON); 1 on a mismatch; 77 when SymPy is not
installed (ctest's SKIP_RETURN_CODE).
"""
import json
import math
import os
import sys

SKIP = 77
REL_TOL = 1e-12
ABS_TOL = 1e-14


def require_sympy():
    try:
        import sympy  # noqa: F401
    except ImportError:
        print("SKIP: SymPy is not installed for %s (apt-get install python3-sympy)" % sys.executable)
        sys.exit(SKIP)


def out_path(name):
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "out", name + ".json")


def _compare_numbers(a, b, where, errors):
    if isinstance(a, dict):
        if not isinstance(b, dict) or set(a) != set(b):
            errors.append("%s: keys differ (%s vs %s)" % (where, sorted(a) if isinstance(a, dict) else a,
                                                         sorted(b) if isinstance(b, dict) else b))
            return
        for k in a:
            _compare_numbers(a[k], b[k], where + "." + k, errors)
    elif isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            errors.append("%s: lengths differ" % where)
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _compare_numbers(x, y, "%s[%d]" % (where, i), errors)
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        if not isinstance(b, (int, float)) or isinstance(b, bool):
            errors.append("%s: %r vs %r" % (where, a, b))
            return
        if not (math.isfinite(a) and math.isfinite(b)):
            errors.append("%s: non-finite %r vs %r" % (where, a, b))
            return
        if abs(a - b) > ABS_TOL + REL_TOL * max(abs(a), abs(b)):
            errors.append("%s: %r vs committed %r" % (where, a, b))
    elif a != b:
        errors.append("%s: %r vs committed %r" % (where, a, b))


def _same_expression(new, old):
    if new == old:
        return True
    import sympy as sp
    try:
        d = sp.simplify(sp.sympify(new) - sp.sympify(old))
    except Exception:  # unparsable: only textual equality counts
        return False
    return d == 0


def main(name, compute):
    require_sympy()
    mode = sys.argv[1] if len(sys.argv) > 1 else "--print"
    result = compute()
    result["anchor"] = name
    text = json.dumps(result, indent=2, sort_keys=True) + "\n"
    if mode == "--write":
        with open(out_path(name), "w") as f:
            f.write(text)
        print("wrote", out_path(name))
        return 0
    if mode == "--print":
        sys.stdout.write(text)
        return 0
    if mode != "--check":
        print("usage: %s [--print|--write|--check]" % sys.argv[0])
        return 2
    with open(out_path(name)) as f:
        committed = json.load(f)
    errors = []
    cf_new, cf_old = result.get("closed_forms", {}), committed.get("closed_forms", {})
    if set(cf_new) != set(cf_old):
        errors.append("closed_forms: names differ: %s vs %s" % (sorted(cf_new), sorted(cf_old)))
    for k in cf_new:
        if k in cf_old and not _same_expression(cf_new[k], cf_old[k]):
            errors.append("closed_forms.%s: %s vs committed %s" % (k, cf_new[k], cf_old[k]))
    _compare_numbers(result.get("numbers"), committed.get("numbers"), "numbers", errors)
    for k in result.get("checks", {}):
        if result["checks"][k] is not True:
            errors.append("checks.%s is %r" % (k, result["checks"][k]))
    if errors:
        print("MISMATCH with %s:" % out_path(name))
        for e in errors:
            print("  " + e)
        return 1
    print("%s: reproduces %s (%d closed forms, numbers to %.0e)" % (name, out_path(name), len(cf_new), REL_TOL))
    for k, v in sorted(cf_new.items()):
        print("  %s = %s" % (k, v))
    return 0

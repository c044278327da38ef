#!/usr/bin/env python3
"""Mutation testing of the shipped library (issue #8 item 2): `make mutants`.

1. Reads the one list of mutants, verify/mutants/mutants.tsv, and checks it
   against the hooks in the library sources (geometry/, stochastic/,
   mechanics/): every listed mutant has a hook NHDIFF_MUTANT("name"), every
   hook is listed, and no hook sits in verify/ or cli/.
2. Configures and builds the instrumented program once (NHDIFF_MUTANTS=ON,
   build tree build-mutants/, target nhdiff only; never installed).
3. Runs `nhdiff verify --quick --json` once with no mutant (every claim must
   pass) and once under each mutant (NHDIFF_MUTANT=name), --jobs at a time.
4. Writes the kill table (papers/mutants.md): for each mutant the claims
   that reject it, each with the sub-check that did (issue 22 item 2: a kill
   counts only when an evidence or power sub-check fails, or a printed
   sub-check's outcome changes from the unmutated run; a claim that fails
   only by a thrown check or a guard is listed apart and kills nothing),
   and whether its hook was reached at all (a hook never reached is a
   harness bug, not a survivor).  The table records the commit and the
   source hash (source_hash(): what `nhdiff report` compares with the hash
   compiled into the program, to say when the table is stale).

`--check-list` only checks the list against the hooks (ctest mutants:list).

Exit status: 0 when the unmutated run passes and every mutant is killed;
1 when a mutant survives, the unmutated run fails, or a hook is not reached;
2 for a harness error (list and sources disagree, build fails).
Standard library only.
"""
import argparse
import concurrent.futures as cf
import datetime
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIST = os.path.join("verify", "mutants", "mutants.tsv")
LIB_DIRS = ("geometry", "stochastic", "mechanics")
FORBIDDEN_DIRS = ("verify", "cli")
# Whitespace (a line break put by clang-format) may sit inside the call.
HOOK = re.compile(r'NHDIFF_MUTANT\(\s*"([A-Za-z0-9_]+)"\s*\)')
REACHED = re.compile(r"mutant '([^']*)' hook reached (\d+) times")
# The sources the hash covers (cmake/source_hash.cmake computes the same).
HASH_DIRS = ("geometry", "stochastic", "mechanics", "verify", "cli")
HASH_EXT = (".hpp", ".cpp", ".h", ".in", ".tsv")


def source_hash():
    """sha256 over the library and claim sources (not tests), in the form of
    cmake/source_hash.cmake: for each file, sorted by path relative to the
    root, "<path>\n<sha256 of its bytes>\n"; the first 16 hex digits."""
    import hashlib
    files = []
    for d in HASH_DIRS:
        for base, _, names in os.walk(os.path.join(ROOT, d)):
            rel_base = os.path.relpath(base, ROOT).replace(os.sep, "/")
            if "/tests" in "/" + rel_base + "/" or rel_base.endswith("/tests"):
                continue
            for fn in names:
                if fn.endswith(HASH_EXT):
                    files.append(rel_base + "/" + fn)
    h = hashlib.sha256()
    for rel in sorted(files):
        with open(os.path.join(ROOT, rel), "rb") as f:
            h.update((rel + "\n" + hashlib.sha256(f.read()).hexdigest() + "\n").encode())
    return h.hexdigest()[:16]


def source_revision():
    """' at commit X' (plus ' with local changes') for the table's run line; '' outside git."""
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""
    return f" at commit {rev}" + (" with local changes" if dirty else "")


def die(msg, code=2):
    print("mutants: " + msg, file=sys.stderr)
    sys.exit(code)


def read_list():
    mutants = []
    with open(os.path.join(ROOT, LIST), encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.startswith("#"):
                continue
            parts = line.split("\t")
            if len(parts) != 3 or not all(p.strip() for p in parts):
                die(f"{LIST}:{n}: expected name<TAB>function<TAB>description")
            mutants.append({"name": parts[0], "function": parts[1], "description": parts[2]})
    names = [m["name"] for m in mutants]
    dup = {x for x in names if names.count(x) > 1}
    if dup:
        die(f"{LIST}: mutants listed twice: {', '.join(sorted(dup))}")
    return mutants


def scan_hooks(dirs):
    hooks = {}
    for d in dirs:
        for base, _, files in os.walk(os.path.join(ROOT, d)):
            if "/tests" in base.replace(os.sep, "/") + "/":
                continue
            for fn in files:
                if not fn.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(base, fn)
                rel = os.path.relpath(path, ROOT)
                with open(path, encoding="utf-8") as f:
                    text = f.read()
                for m in HOOK.finditer(text):
                    ln = text.count("\n", 0, m.start()) + 1
                    hooks.setdefault(m.group(1), []).append(f"{rel}:{ln}")
    hooks.pop("name", None)  # the macro's own documentation
    return hooks


def check_list(mutants):
    hooks = scan_hooks(LIB_DIRS)
    stray = scan_hooks(FORBIDDEN_DIRS)
    if stray:
        die("hooks outside the library: " + ", ".join(f"{k} ({v[0]})" for k, v in stray.items()))
    listed = {m["name"] for m in mutants}
    missing = sorted(listed - hooks.keys())
    unlisted = sorted(hooks.keys() - listed)
    if missing:
        die(f"listed in {LIST} but without a hook in the library: {', '.join(missing)}")
    if unlisted:
        die(f"hooks not listed in {LIST}: {', '.join(unlisted)}")
    for m in mutants:
        m["sites"] = hooks[m["name"]]


def build(build_dir, jobs):
    cfg = ["cmake", "-S", ROOT, "-B", build_dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
           "-DNHDIFF_WERROR=ON", "-DNHDIFF_MUTANTS=ON", "-DNHDIFF_BUILD_BENCH=OFF",
           "-DNHDIFF_PYTHON=OFF"]
    t0 = time.time()
    for cmd in (cfg, ["cmake", "--build", build_dir, "-j", str(jobs), "--target", "nhdiff"]):
        r = subprocess.run(cmd, cwd=ROOT)
        if r.returncode != 0:
            die("instrumented build failed: " + " ".join(cmd))
    return time.time() - t0


def exact_alternation(ids):
    meta = set("\\^$.|?*+()[]{}")
    return "|".join("".join("\\" + ch if ch in meta else ch for ch in i) for i in sorted(ids))


def run_verify(exe, mutant, args, claim_filter=None):
    env = dict(os.environ)
    env.pop("NHDIFF_MUTANT", None)
    if mutant:
        env["NHDIFF_MUTANT"] = mutant
    cmd = [exe, "verify", "--quick", "--json"]
    flt = claim_filter if claim_filter is not None else args.filter
    if flt:
        cmd += ["--filter", flt]
    t0 = time.time()
    try:
        r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=args.timeout)
        out, err, rc = r.stdout, r.stderr, r.returncode
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        rc = "timeout"
    res = {"mutant": mutant, "rc": rc, "seconds": time.time() - t0, "verdicts": None,
           "hits": None, "banner": "INSTRUMENTED BUILD" in err, "stderr_tail": err[-2000:]}
    try:
        doc = json.loads(out)
        res["verdicts"] = {c["id"]: c["verdict"] for c in doc["claims"]}
        # What rejected: failed evidence/power sub-checks, and every printed
        # sub-check's outcome (compared with the unmutated run's later).
        res["rejecting"] = {c["id"]: [s["name"] for s in c.get("subchecks", [])
                                      if s.get("basis") in ("evidence", "power") and not s.get("ok")]
                            for c in doc["claims"]}
        res["printed"] = {c["id"]: {s["name"]: s.get("outcome") for s in c.get("subchecks", [])
                                    if s.get("basis") == "printed"}
                          for c in doc["claims"]}
        res["residuals"] = {c["id"]: c.get("residual") for c in doc["claims"]}
        res["seconds_by_claim"] = {c["id"]: c.get("seconds") or 0.0 for c in doc["claims"]}
    except (ValueError, KeyError, TypeError):
        pass
    for m in REACHED.finditer(err):
        if m.group(1) == (mutant or ""):
            res["hits"] = int(m.group(2))
    return res


def md_escape(s):
    return s.replace("|", "\\|")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build-mutants"))
    ap.add_argument("--jobs", type=int, default=2, help="verify runs at a time (default 2)")
    ap.add_argument("--build-jobs", type=int, default=2)
    ap.add_argument("--no-build", action="store_true", help="use the existing instrumented build")
    ap.add_argument("--only", default="", help="comma-separated mutants (default: all); no table")
    ap.add_argument("--filter", default="", help="claim filter for nhdiff verify (debugging; no table)")
    ap.add_argument("--timeout", type=float, default=1800.0, help="seconds per verify run")
    ap.add_argument("--reuse", default="",
                    help="results JSON of an earlier run (--json-out): keep its results, rerun only the "
                         "mutants of --only (and the unmutated run), then write the whole table")
    ap.add_argument("--table-only", action="store_true",
                    help="with --reuse: run nothing, write the table from the reused results")
    ap.add_argument("--two-stage", action="store_true",
                    help="run the slow claims (>= --heavy-seconds in the unmutated run) only under the "
                         "mutants that the other claims do not kill (saves CPU; the table says so)")
    ap.add_argument("--heavy-seconds", type=float, default=5.0)
    ap.add_argument("--out", default=os.path.join(ROOT, "papers", "mutants.md"))
    ap.add_argument("--json-out", default="", help="also write the raw results as JSON here")
    ap.add_argument("--check-list", action="store_true",
                    help="only check verify/mutants/mutants.tsv against the hooks (ctest mutants:list)")
    ap.add_argument("--source-hash", action="store_true", help="print the source hash and exit")
    args = ap.parse_args()

    if args.source_hash:
        print(source_hash())
        return 0
    mutants = read_list()
    check_list(mutants)
    if args.check_list:
        print(f"mutants: the {len(mutants)} mutants of {LIST} and the hooks in the library agree")
        return 0
    if args.only:
        want = set(args.only.split(","))
        unknown = want - {m["name"] for m in mutants}
        if unknown:
            die("--only: unknown mutants: " + ", ".join(sorted(unknown)))
        mutants = [m for m in mutants if m["name"] in want]
    partial = bool((args.only and not args.reuse) or args.filter)
    reused = {}
    all_mutants = mutants
    if args.reuse:
        with open(args.reuse, encoding="utf-8") as f:
            reused = {(None if k == "None" else k): v for k, v in json.load(f).items()}
        if args.only or args.table_only:
            all_mutants = read_list()
            check_list(all_mutants)

    t_start = time.time()
    if args.table_only:
        if not args.reuse:
            die("--table-only needs --reuse")
        args.no_build = True
        mutants = []
    build_s = 0.0 if args.no_build else build(args.build_dir, args.build_jobs)
    exe = os.path.join(args.build_dir, "nhdiff")
    if not os.access(exe, os.X_OK):
        die(f"no instrumented program at {exe}")

    print(f"mutants: {len(mutants)} mutants, {args.jobs} runs at a time", flush=True)
    results = {}
    heavy = []

    def save():  # after every run, so that an interrupted run keeps what it has
        if args.json_out:
            with open(args.json_out, "w", encoding="utf-8") as f:
                json.dump({str(k): v for k, v in results.items()}, f, indent=1)

    def report(label, r):
        save()
        nfail = sum(v == "failed" for v in (r["verdicts"] or {}).values())
        print(f"  {label:32s} {r['seconds']:6.0f} s  rc {r['rc']}  failed claims {nfail}"
              f"  hook hits {r['hits']}", flush=True)

    with cf.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        if args.two_stage and not args.filter:
            r = run_verify(exe, None, args)
            results[None] = r
            report("(no mutant)", r)
            if r["verdicts"] is None:
                die("the unmutated run gave no JSON:\n" + r["stderr_tail"], 1)
            heavy = sorted(k for k, v in r.get("seconds_by_claim", {}).items() if v >= args.heavy_seconds)
            light_filter = "^(?!(?:" + exact_alternation(heavy) + ")$)" if heavy else ""
            heavy_filter = "^(?:" + exact_alternation(heavy) + ")$"
            print(f"mutants: two stages; slow claims run only under survivors: {', '.join(heavy)}", flush=True)
            futs = {pool.submit(run_verify, exe, m["name"], args, light_filter): m["name"] for m in mutants}
            second = {}
            for fut in cf.as_completed(futs):
                r = fut.result()
                name = futs[fut]
                results[name] = r
                report(name, r)
                if heavy and r["verdicts"] is not None and not any(v == "failed" for v in r["verdicts"].values()):
                    second[pool.submit(run_verify, exe, name, args, heavy_filter)] = name
            for fut in cf.as_completed(second):
                r2 = fut.result()
                name = second[fut]
                r = results[name]
                r["verdicts"].update(r2["verdicts"] or {})
                r["hits"] = (r["hits"] or 0) + (r2["hits"] or 0)
                r["seconds"] += r2["seconds"]
                report(name + " (slow claims)", r2)
            for name, r in results.items():
                if name is not None and r["verdicts"] is not None:
                    r["not_run"] = sorted(set(results[None]["verdicts"]) - set(r["verdicts"]))
        else:
            futs = {} if args.table_only else {pool.submit(run_verify, exe, None, args): None}
            for m in mutants:
                futs[pool.submit(run_verify, exe, m["name"], args)] = m["name"]
            for fut in cf.as_completed(futs):
                r = fut.result()
                results[futs[fut]] = r
                report(futs[fut] or "(no mutant)", r)

    if None not in results:
        results[None] = reused[None]
    for m in all_mutants:
        if m["name"] not in results:
            if m["name"] not in reused:
                die(f"--reuse: no result for mutant {m['name']}")
            results[m["name"]] = reused[m["name"]]
    mutants = all_mutants
    base = results[None]
    if not heavy:  # reused two-stage results: the slow claims are those some mutant did not run
        heavy = sorted(set().union(*[set(r.get("not_run") or []) for k, r in results.items() if k]))
    bad = []
    if not base["banner"]:
        bad.append("the program did not announce itself as an instrumented build")
    if base["verdicts"] is None:
        die("the unmutated run gave no JSON:\n" + base["stderr_tail"], 1)
    base_failed = sorted(k for k, v in base["verdicts"].items() if v == "failed")
    if base_failed:
        bad.append("the unmutated run fails: " + ", ".join(base_failed))

    rows, survivors, unreached, crashed = [], [], [], []
    for m in mutants:
        r = results[m["name"]]
        if r["verdicts"] is None:
            kills, status = [], f"program failed without a verdict table (rc {r['rc']})"
            crashed.append(m["name"])
        else:
            failed = sorted(k for k, v in r["verdicts"].items()
                            if v == "failed" and base["verdicts"].get(k) != "failed")
            kills, loose = [], []
            for k in failed:
                why = list((r.get("rejecting") or {}).get(k, []))
                base_pr = (base.get("printed") or {}).get(k, {})
                for name, outcome in ((r.get("printed") or {}).get(k, {})).items():
                    if outcome != base_pr.get(name):
                        why.append(f"{name}: {base_pr.get(name)} -> {outcome}")
                if why or "rejecting" not in r:  # results of an old run carry no sub-checks
                    kills.append((k, why))
                else:
                    loose.append(k)
            r["loose"] = loose
            status = "killed" if kills else "SURVIVED"
        if not r["hits"]:
            status = "HOOK NOT REACHED (harness bug)"
            unreached.append(m["name"])
        elif not kills and r["verdicts"] is not None:
            survivors.append(m["name"])
        changed = []
        if r["verdicts"] is not None:
            changed = sorted(k for k, v in r["verdicts"].items()
                             if v not in ("failed", base["verdicts"].get(k)))
        rows.append((m, r, kills, status, changed))

    killed = sum(1 for _, _, k, s, _ in rows if k and s == "killed")
    total_s = time.time() - t_start
    summary = (f"{killed} of {len(mutants)} mutants killed; survivors: {', '.join(survivors) or 'none'}; "
               f"hooks never reached: {', '.join(unreached) or 'none'}; "
               f"runs without a verdict table: {', '.join(crashed) or 'none'}")
    print("mutants: " + summary)
    print(f"mutants: instrumented build {build_s:.0f} s, all of `make mutants` {total_s:.0f} s")

    if args.json_out:
        with open(args.json_out, "w", encoding="utf-8") as f:
            json.dump({str(k): v for k, v in results.items()}, f, indent=1)

    if not partial:
        lines = [
            "# Mutation testing: the kill table",
            "",
            "Generated by `make mutants` (scripts/mutants.py); do not edit by hand.",
            "",
            "An instrumented build of `nhdiff` (CMake option `NHDIFF_MUTANTS=ON`, never installed)",
            "carries the plausible mistakes listed in `verify/mutants/mutants.tsv`, each behind a hook",
            "`if (NHDIFF_MUTANT(\"name\")) ...` at the place where the shipped library computes the",
            "thing (`geometry/include/nhdiff/mutation.hpp`; in the normal build the hook is the",
            "constant `false`). `nhdiff verify --quick --json` runs once with no mutant (every claim",
            "must pass) and once under each mutant (`NHDIFF_MUTANT=name`). A mutant is killed by",
            "a claim whose verdict is `failed` under it because a sub-check rejected it: an evidence",
            "or power sub-check failed, or a printed sub-check's outcome changed (named after the",
            "claim); a claim that failed only by a thrown check or a guard kills nothing and is",
            "listed apart. Its hook must be reached at least once. `sources` is the hash that",
            "`nhdiff report` compares with the program's own to say when this table is stale.",
            "",
            f"Run: {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}"
            f"{source_revision()}, sources {source_hash()}, "
            f"quick mode, default seed; unmutated run: "
            + (f"{len(base['verdicts'])} claims, none failed" if not base_failed else
               "FAILED: " + ", ".join(base_failed))
            + f" ({base['seconds']:.0f} s)."
            + (f" Two stages (`--two-stage`): the slow claims {', '.join(f'`{h}`' for h in heavy)}"
               " (each >= " + f"{args.heavy_seconds:g}" + " s in the unmutated run) ran only under the"
               " mutants that the other claims did not kill." if heavy else ""),
            "",
            "| mutant | mistake | site (file: function) | hook hits | killing claims | count |",
            "|---|---|---|---|---|---|",
        ]
        for m, r, kills, status, changed in rows:
            site = "<br>".join(f"`{s.rsplit(':', 1)[0]}`" for s in sorted(set(m["sites"])))
            site += f": `{m['function']}`"
            kl = ", ".join(f"`{k}`" + (f" ({'; '.join(w[:3])})" if w else "") for k, w in kills) \
                if kills else f"**{status}**"
            if r.get("loose"):
                kl += " (failed without a rejecting sub-check: " + ", ".join(f"`{k}`" for k in r["loose"]) + ")"
            if changed:
                kl += " (verdict changed, not failed: " + ", ".join(f"`{k}`" for k in changed) + ")"
            if r.get("not_run"):
                kl += " (slow claims not run: killed already)"
            lines.append(f"| `{m['name']}` | {md_escape(m['description'])} | {site} | "
                         f"{r['hits'] if r['hits'] is not None else 0} | {md_escape(kl)} | {len(kills)} |")
        lines += ["", "Summary: " + summary + ".", ""]
        with open(args.out, "w", encoding="utf-8") as f:
            f.write("\n".join(lines))
        print(f"mutants: wrote {os.path.relpath(args.out, ROOT)}")

    for b in bad:
        print("mutants: " + b, file=sys.stderr)
    return 1 if (bad or survivors or unreached) else 0


if __name__ == "__main__":
    sys.exit(main())

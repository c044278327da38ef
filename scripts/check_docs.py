#!/usr/bin/env python3
"""Check the user documentation (README.md and docs/*.md) against the tree and the program.

Usage:
    check_docs.py REPO_ROOT NHDIFF_BINARY
    check_docs.py --self-test REPO_ROOT NHDIFF_BINARY

Exit status 0 when the documentation is consistent, 1 with one line per problem otherwise,
2 on a usage error.  Standard library only.

What is checked:

(a) every relative Markdown link in README.md and docs/*.md (inline links, images and
    reference definitions, outside code) points to a file or directory of the repository
    (tracked or untracked-but-not-ignored when REPO_ROOT is a git work tree, else any file
    under REPO_ROOT), and a `#fragment` into a Markdown file names one of its headings;
(b) no such file mentions DESIGN.md or CLAIMS.md: those files are not shipped with the
    repository, so the user documentation must not send readers to them;
(c) docs/json.md against the program: for each section `## nhdiff <cmd> ...` the commands
    listed under "**Checked against:**" (bullets of the form - `nhdiff ...`; `{tmp}` is a
    temporary directory) are run; their stdout must be one JSON document; every field whose
    "present" cell is `always` must appear, and every field printed must be documented.  The
    top-level object is described by the first table after the `##` heading; a `###` heading
    names nested objects by paths in backticks (`claims[]`, `claims[].erratum`, ...).  A
    `simulate --out FILE.json` file is checked like stdout.  Every subcommand whose --help
    offers --json must have a section, and every documented object path must occur in the
    checked output;
(d) docs/glossary.md explains (as `id` in backticks) every claim id of `nhdiff verify --list`.

--self-test runs the checks on the real tree (they must pass), then on in-memory copies of the
documents with deliberate faults (a broken link, a broken anchor, a DESIGN.md mention, a
renamed field in docs/json.md, a claim id missing from the glossary), each of which must be
reported.
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import unicodedata

TIMEOUT_S = 120  # per command; the whole set takes a few seconds

# --------------------------------------------------------------------------------------------
# Markdown helpers


def doc_files(root):
    """README.md and docs/*.md, as paths relative to root."""
    out = []
    if os.path.isfile(os.path.join(root, "README.md")):
        out.append("README.md")
    ddir = os.path.join(root, "docs")
    if os.path.isdir(ddir):
        out += sorted("docs/" + f for f in os.listdir(ddir) if f.endswith(".md"))
    return out


def read_texts(root):
    texts = {}
    for rel in doc_files(root):
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            texts[rel] = f.read()
    return texts


FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})")


def strip_code(text):
    """Blank out fenced code blocks and inline code spans, keeping line numbers and columns."""
    lines = text.split("\n")
    out = []
    fence = None
    for line in lines:
        m = FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)[0] * len(m.group(1))
            out.append("")
            continue
        if fence is not None:
            if line.strip().startswith(fence) and line.strip().strip(fence[0]) == "":
                fence = None
            out.append("")
            continue
        out.append(re.sub(r"(`+)(.+?)\1", lambda s: " " * len(s.group(0)), line))
    return "\n".join(out)


def heading_slugs(text):
    """GitHub-style anchors of the headings of a Markdown text."""
    slugs = set()
    seen = {}
    for line in strip_fences_only(text).split("\n"):
        m = re.match(r"^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        h = m.group(1)
        h = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", h)  # links -> their text
        h = h.replace("`", "").replace("*", "")
        h = h.lower()
        h = "".join(ch for ch in h if ch in " -_" or unicodedata.category(ch)[0] in "LN")
        h = h.replace(" ", "-")
        n = seen.get(h, 0)
        seen[h] = n + 1
        slugs.add(h if n == 0 else "%s-%d" % (h, n))
    return slugs


def strip_fences_only(text):
    out, fence = [], None
    for line in text.split("\n"):
        m = FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)[0] * len(m.group(1))
            out.append("")
        elif fence is not None:
            if line.strip().startswith(fence) and line.strip().strip(fence[0]) == "":
                fence = None
            out.append("")
        else:
            out.append(line)
    return "\n".join(out)


INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*(<[^>]*>|[^)\s]+)(?:\s+(?:\"[^\"]*\"|'[^']*'|\([^)]*\)))?\s*\)")
REF_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*(<[^>]*>|\S+)", re.M)


def links_of(text):
    """(line number, target) of every link outside code."""
    clean = strip_code(text)
    found = []
    for rx in (INLINE_LINK, REF_DEF):
        for m in rx.finditer(clean):
            target = m.group(1)
            if target.startswith("<") and target.endswith(">"):
                target = target[1:-1]
            line = clean.count("\n", 0, m.start()) + 1
            found.append((line, target))
    return sorted(found)


def repo_files(root):
    """Files of the repository: tracked plus untracked-not-ignored in a git work tree."""
    try:
        r = subprocess.run(
            ["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            capture_output=True, timeout=60)
        if r.returncode == 0:
            files = {f for f in r.stdout.decode("utf-8", "replace").split("\0") if f}
            return {f for f in files if os.path.exists(os.path.join(root, f))}
    except (OSError, subprocess.SubprocessError):
        pass
    files = set()
    for d, _, fs in os.walk(root):
        if "/.git" in d.replace(os.sep, "/") + "/":
            continue
        for f in fs:
            files.add(os.path.relpath(os.path.join(d, f), root).replace(os.sep, "/"))
    return files


# --------------------------------------------------------------------------------------------
# (a) links and (b) mentions


def check_links(root, texts, files):
    problems = []
    dirs = set()
    for f in files:
        parts = f.split("/")
        for i in range(1, len(parts)):
            dirs.add("/".join(parts[:i]))
    for rel, text in texts.items():
        base = os.path.dirname(rel)
        for line, target in links_of(text):
            if re.match(r"^[A-Za-z][A-Za-z0-9+.-]*:", target) or target.startswith("//"):
                continue  # http:, https:, mailto:, ...
            path, _, frag = target.partition("#")
            path = path.split("?")[0]
            if not path:  # a fragment into the same file
                dest = rel
            else:
                joined = path.lstrip("/") if path.startswith("/") else os.path.join(base, path)
                dest = os.path.normpath(joined).replace(os.sep, "/")
                if dest.startswith("../") or dest == "..":
                    problems.append("%s:%d: link '%s' leaves the repository" % (rel, line, target))
                    continue
                if dest not in files and dest.rstrip("/") not in dirs:
                    problems.append("%s:%d: link '%s': no file %s in the repository"
                                    % (rel, line, target, dest))
                    continue
            if frag and dest.endswith(".md"):
                dtext = texts.get(dest)
                if dtext is None:
                    with open(os.path.join(root, dest), encoding="utf-8") as f:
                        dtext = f.read()
                if frag.lower() not in heading_slugs(dtext):
                    problems.append("%s:%d: link '%s': %s has no heading with anchor #%s"
                                    % (rel, line, target, dest, frag))
    return problems


UPSTREAM = re.compile(r"\b(DESIGN|CLAIMS)\.md\b")


def check_mentions(texts):
    problems = []
    for rel, text in texts.items():
        for i, line in enumerate(text.split("\n"), 1):
            for m in UPSTREAM.finditer(line):
                problems.append("%s:%d: mentions %s, which is not shipped with the repository "
                                "(point to docs/json.md, docs/glossary.md or docs/conventions.md)"
                                % (rel, i, m.group(0)))
    return problems


# --------------------------------------------------------------------------------------------
# (c) docs/json.md against the program


def table_rows(lines, start):
    """Rows (lists of cells) of the Markdown table starting at lines[start]; and the end index."""
    rows = []
    i = start
    while i < len(lines) and lines[i].lstrip().startswith("|"):
        rows.append(split_row(lines[i]))
        i += 1
    return rows, i


def split_row(line):
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|") and not s.endswith("\\|"):
        s = s[:-1]
    cells, cur, k = [], "", 0
    while k < len(s):
        if s[k] == "\\" and k + 1 < len(s) and s[k + 1] == "|":
            cur += "|"
            k += 2
            continue
        if s[k] == "|":
            cells.append(cur.strip())
            cur = ""
        else:
            cur += s[k]
        k += 1
    cells.append(cur.strip())
    return cells


def parse_json_doc(text):
    """{cmd: {"commands": [...], "tables": {path: {field: always?}}, "line": n}} and problems."""
    problems = []
    spec = {}
    lines = text.split("\n")
    code = strip_fences_only(text).split("\n")
    cur = None
    paths = None  # object paths the next table describes
    in_checked = False
    i = 0
    while i < len(lines):
        line = code[i]
        m2 = re.match(r"^##\s+(.*)$", line)
        m3 = re.match(r"^###\s+(.*)$", line)
        if m2 and not line.startswith("###"):
            in_checked = False
            mc = re.match(r"^`?nhdiff\s+([a-z][a-z-]*)\b", m2.group(1).strip())
            if mc:
                cmd = mc.group(1)
                if cmd in spec:
                    problems.append("docs/json.md:%d: second section for nhdiff %s" % (i + 1, cmd))
                cur = spec.setdefault(cmd, {"commands": [], "tables": {}, "line": i + 1})
                paths = [""]
            else:
                cur, paths = None, None
            i += 1
            continue
        if m3 and cur is not None:
            in_checked = False
            found = re.findall(r"`([^`]+)`", m3.group(1))
            found = [p for p in found if re.match(r"^[A-Za-z_][A-Za-z0-9_]*(\[\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[\])?)*$", p)]
            paths = found or None  # a ### without an object path describes no table
            i += 1
            continue
        if cur is None:
            i += 1
            continue
        if re.match(r"^\*\*Checked against:?\*\*", line.strip()):
            in_checked = True
            i += 1
            continue
        if in_checked:
            mb = re.match(r"^\s*[-*]\s+`(nhdiff\s[^`]*)`\s*$", lines[i])
            if mb:
                cur["commands"].append((i + 1, mb.group(1)))
                i += 1
                continue
            if line.strip() == "":
                i += 1
                continue
            in_checked = False
        if line.lstrip().startswith("|"):
            rows, end = table_rows(lines, i)
            if paths:
                header = [c.lower() for c in rows[0]]
                if "field" not in header or "present" not in header:
                    problems.append("docs/json.md:%d: table needs 'field' and 'present' columns"
                                    % (i + 1))
                else:
                    fi, pi = header.index("field"), header.index("present")
                    fields = {}
                    for k, row in enumerate(rows[2:], start=i + 3):
                        if len(row) <= max(fi, pi):
                            problems.append("docs/json.md:%d: short table row" % k)
                            continue
                        mf = re.match(r"^`([^`]+)`", row[fi])
                        if not mf:
                            problems.append("docs/json.md:%d: field cell without `name`" % k)
                            continue
                        name = mf.group(1)
                        if name in fields:
                            problems.append("docs/json.md:%d: field `%s` documented twice" % (k, name))
                        fields[name] = row[pi].strip().strip("`*_ ").lower() == "always"
                    for p in paths:
                        if p in cur["tables"]:
                            problems.append("docs/json.md:%d: second table for `%s`" % (i + 1, p))
                        cur["tables"][p] = fields
                paths = None  # one table per heading
            i = end
            continue
        i += 1
    for cmd, s in spec.items():
        if not s["commands"]:
            problems.append("docs/json.md:%d: section nhdiff %s has no '**Checked against:**' "
                            "commands" % (s["line"], cmd))
        if "" not in s["tables"]:
            problems.append("docs/json.md:%d: section nhdiff %s has no top-level field table"
                            % (s["line"], cmd))
    return spec, problems


def resolve(doc, path):
    """The objects at `path` in doc (a[] flattens array a)."""
    objs = [doc]
    if path == "":
        return [o for o in objs if isinstance(o, dict)]
    for seg in path.split("."):
        arr = seg.endswith("[]")
        key = seg[:-2] if arr else seg
        nxt = []
        for o in objs:
            if not isinstance(o, dict) or key not in o:
                continue
            v = o[key]
            if arr:
                if isinstance(v, list):
                    nxt += v
            else:
                nxt.append(v)
        objs = nxt
    return [o for o in objs if isinstance(o, dict)]


def check_output(cmd, label, doc, tables, seen):
    problems = []
    for path, fields in sorted(tables.items()):
        objs = resolve(doc, path)
        if objs:
            seen.add(path)
        where = path or "top level"
        for o in objs:
            for f, always in sorted(fields.items()):
                if always and f not in o:
                    problems.append("docs/json.md: nhdiff %s: field `%s` (%s) is documented as "
                                    "always present but `%s` did not print it"
                                    % (cmd, f, where, label))
            for f in sorted(o):
                if f not in fields:
                    problems.append("docs/json.md: nhdiff %s: `%s` prints field `%s` (%s), "
                                    "which is not documented" % (cmd, label, f, where))
    # report each problem once (array elements repeat them)
    return list(dict.fromkeys(problems))


def run(binary, args, tmp=None):
    try:
        r = subprocess.run([binary] + args, capture_output=True, timeout=TIMEOUT_S, cwd=tmp)
    except subprocess.TimeoutExpired:
        return None, "", "timed out after %d s" % TIMEOUT_S
    except OSError as e:
        return None, "", str(e)
    return r.returncode, r.stdout.decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace")


def json_subcommands(binary):
    """Subcommands whose --help offers --json."""
    rc, out, err = run(binary, ["--help"])
    if rc != 0:
        return None, "%s --help failed (%s): %s" % (binary, rc, err.strip()[:200])
    subs, on = [], False
    for line in out.split("\n"):
        if re.match(r"^Subcommands:", line):
            on = True
            continue
        if on:
            m = re.match(r"^\s+([a-z][a-z-]*)\s", line)
            if m:
                subs.append(m.group(1))
            elif line.strip() == "":
                continue
            else:
                on = False
    have = []
    for s in subs:
        rc, out, _ = run(binary, [s, "--help"])
        if rc == 0 and re.search(r"(^|\s)--json\b", out):
            have.append(s)
    return have, None


def check_json_doc(texts, binary, outputs_cache):
    problems = []
    text = texts.get("docs/json.md")
    if text is None:
        return ["docs/json.md: missing"]
    spec, p = parse_json_doc(text)
    problems += p
    subs, err = json_subcommands(binary)
    if err:
        problems.append(err)
    else:
        for s in subs:
            if s not in spec:
                problems.append("docs/json.md: nhdiff %s takes --json but has no section "
                                "'## nhdiff %s ... --json'" % (s, s))
    for cmd, s in sorted(spec.items()):
        seen = set()
        for line, command in s["commands"]:
            outs = outputs_cache.get(command)
            if outs is None:
                outs = run_documented(binary, command)
                outputs_cache[command] = outs
            if isinstance(outs, str):
                problems.append("docs/json.md:%d: `%s`: %s" % (line, command, outs))
                continue
            argv = shlex.split(command)
            if len(argv) < 2 or argv[1] != cmd:
                problems.append("docs/json.md:%d: `%s` is not an nhdiff %s command"
                                % (line, command, cmd))
            for label, doc in outs:
                problems += check_output(cmd, label, doc, s["tables"], seen)
        for path in sorted(set(s["tables"]) - seen):
            problems.append("docs/json.md: nhdiff %s: documented object `%s` did not occur in "
                            "the output of the checked commands" % (cmd, path or "top level"))
    return problems


def run_documented(binary, command):
    """[(label, parsed JSON)] for one documented command, or an error string."""
    argv = shlex.split(command)
    with tempfile.TemporaryDirectory(prefix="check_docs.") as tmp:
        argv = [a.replace("{tmp}", tmp) for a in argv[1:]]
        rc, out, err = run(binary, argv, tmp)
        if rc is None:
            return err
        if rc != 0:
            return "exit status %d: %s" % (rc, err.strip().split("\n")[-1][:300])
        try:
            docs = [(command, json.loads(out))]
        except ValueError as e:
            return "stdout is not one JSON document (%s)" % e
        for k, a in enumerate(argv[:-1]):
            if a == "--out" and argv[k + 1].endswith(".json"):
                try:
                    with open(argv[k + 1], encoding="utf-8") as f:
                        docs.append(("the file of --out " + command.split("--out", 1)[1].split()[0],
                                     json.load(f)))
                except (OSError, ValueError) as e:
                    return "--out file: %s" % e
        return docs


# --------------------------------------------------------------------------------------------
# (d) claim ids in the glossary


def check_glossary(texts, binary, cache):
    text = texts.get("docs/glossary.md")
    if text is None:
        return ["docs/glossary.md: missing"]
    if "__list__" not in cache:
        rc, out, err = run(binary, ["verify", "--list", "--json"])
        if rc != 0:
            return ["nhdiff verify --list --json failed (%s): %s" % (rc, err.strip()[:200])]
        cache["__list__"] = [c["id"] for c in json.loads(out)["claims"]]
    present = set(re.findall(r"`([^`]+)`", text))
    return ["docs/glossary.md: claim id `%s` (nhdiff verify --list) is not explained" % cid
            for cid in cache["__list__"] if cid not in present]


# --------------------------------------------------------------------------------------------


def check_all(root, binary, texts, files, cache):
    problems = []
    problems += check_links(root, texts, files)
    problems += check_mentions(texts)
    problems += check_json_doc(texts, binary, cache)
    problems += check_glossary(texts, binary, cache)
    return problems


def self_test(root, binary):
    texts = read_texts(root)
    files = repo_files(root)
    cache = {}
    failures = []
    base = check_all(root, binary, texts, files, cache)
    if base:
        failures.append("the unmodified documentation does not pass:")
        failures += ["  " + p for p in base]

    def expect(name, mutate, pattern):
        t = dict(texts)
        mutate(t)
        got = check_all(root, binary, t, files, cache)
        if not any(re.search(pattern, p) for p in got):
            failures.append("self-test '%s': expected a problem matching /%s/, got %s"
                            % (name, pattern, got or "none"))

    expect("broken link",
           lambda t: t.__setitem__("README.md", t["README.md"] + "\nSee [x](docs/no_such_file.md).\n"),
           r"README\.md:\d+: link 'docs/no_such_file\.md'")
    expect("broken anchor",
           lambda t: t.__setitem__("docs/glossary.md",
                                   t["docs/glossary.md"] + "\n[y](json.md#no-such-heading)\n"),
           r"no heading with anchor #no-such-heading")
    expect("link out of the repository",
           lambda t: t.__setitem__("docs/sde.md", t["docs/sde.md"] + "\n[z](../../etc/passwd)\n"),
           r"leaves the repository")
    expect("DESIGN.md mention",
           lambda t: t.__setitem__("docs/conventions.md",
                                   t["docs/conventions.md"] + "\nSee DESIGN.md.\n"),
           r"docs/conventions\.md:\d+: mentions DESIGN\.md")
    expect("renamed field",
           lambda t: t.__setitem__("docs/json.md",
                                   t["docs/json.md"].replace("| `survivors` |", "| `survivor` |", 1)),
           r"`survivors`.*not documented")
    expect("field that is not printed",
           lambda t: t.__setitem__("docs/json.md", t["docs/json.md"].replace(
               "| `survivors` |", "| `points` | array | always | x |\n| `survivors` |", 1)),
           r"field `points` .* always present")
    expect("claim id missing from the glossary",
           lambda t: t.__setitem__("docs/glossary.md",
                                   t["docs/glossary.md"].replace("`e:JK`", "e:JK")),
           r"claim id `e:JK`")
    if failures:
        for f in failures:
            print(f)
        return 1
    print("check_docs self-test: ok (the documentation passes, and 7 deliberate faults are caught)")
    return 0


def main(argv):
    args = argv[1:]
    selftest = False
    if args and args[0] == "--self-test":
        selftest = True
        args = args[1:]
    if len(args) != 2 or args[0].startswith("-"):
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    root, binary = os.path.abspath(args[0]), os.path.abspath(args[1])
    if not os.path.isfile(os.path.join(root, "README.md")):
        print("check_docs: %s has no README.md" % root, file=sys.stderr)
        return 2
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        print("check_docs: %s is not an executable" % binary, file=sys.stderr)
        return 2
    if selftest:
        return self_test(root, binary)
    problems = check_all(root, binary, read_texts(root), repo_files(root), {})
    for p in problems:
        print(p)
    if not problems:
        print("check_docs: ok (%d Markdown files, docs/json.md matches %s)"
              % (len(doc_files(root)), binary))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

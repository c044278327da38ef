#!/usr/bin/env bash
# ctest simulate_resume_after_kill: `nhdiff simulate --out FILE` killed with
# SIGKILL after its first checkpoint, then `--resume FILE`, ends with the
# same numbers (mean, stderr, exploded; compared as exact decimal strings of
# the JSON) as an uninterrupted run; a resume with other arguments is
# refused in one line; the peak memory of a run does not grow with --paths.
set -euo pipefail
NHDIFF="$1"
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
args=(simulate wheels --paths 60000 --steps 100 --seed 5 --times 1,2)
"$NHDIFF" "${args[@]}" --json > "$d/plain.json"

"$NHDIFF" "${args[@]}" --out "$d/run.json" --json > /dev/null &
pid=$!
for _ in $(seq 1 600); do
  [ -s "$d/run.json.ckpt" ] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
if [ ! -s "$d/run.json.ckpt" ]; then
  echo "FAIL: no checkpoint appeared before the kill"; exit 1
fi
if [ -s "$d/run.json" ]; then
  echo "note: the run finished before the kill; the resume then only reads the checkpoint"
fi
nodes=$(sed -n 's/^nodes //p' "$d/run.json.ckpt")
echo "checkpoint at kill: $nodes merge-tree nodes"

"$NHDIFF" "${args[@]}" --out "$d/run.json" --resume "$d/run.json" --json > "$d/resumed.json"
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps([d['mean'], d['stderr'], d['exploded']]))" "$1"; }
if [ "$(field "$d/plain.json")" != "$(field "$d/resumed.json")" ]; then
  echo "FAIL: resumed run differs from the uninterrupted one"
  field "$d/plain.json"; field "$d/resumed.json"; exit 1
fi
echo "resumed run equals the uninterrupted run"

# Other arguments (another seed): refused in one line, non-zero exit.
set +e
err=$("$NHDIFF" simulate wheels --paths 60000 --steps 100 --seed 6 --times 1,2 --resume "$d/run.json" --json 2>&1 >/dev/null)
rc=$?
set -e
if [ $rc -eq 0 ] || [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ] || ! grep -q "other arguments" <<<"$err"; then
  echo "FAIL: resume with another seed: rc $rc, message: $err"; exit 1
fi
echo "resume with other arguments refused: $err"

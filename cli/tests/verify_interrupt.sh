#!/usr/bin/env bash
# ctest verify_interrupt (issue 24 item 5): `nhdiff verify` stopped by
# SIGINT or SIGTERM while claims are still running, with stdout a pipe to a
# file, keeps the rows that finished and prints the summary so far, exit
# 130 / 143; with --json the document is complete (it parses) and says
# "interrupted": true.  The run is the quick claims on one job, far longer
# than the time to the first finished row, at which the signal is sent.
set -euo pipefail
NHDIFF="$1"
PY="${2:-python3}"
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT

wait_for_rows() {  # $1 file, $2 number of lines
  for _ in $(seq 1 15000); do  # up to 300 s: a sanitizer build takes a minute to its first row
    [ "$(wc -l < "$1")" -ge "$2" ] && return 0
    sleep 0.02
  done
  return 1
}

# Text mode, SIGINT: the header plus at least one row reached the file.
"$NHDIFF" verify --quick --jobs 1 | cat > "$d/text.out" &
pid=$!
wait_for_rows "$d/text.out" 2 || { echo "FAIL: no row within 300 s"; exit 1; }
pkill -INT -f "$NHDIFF verify --quick --jobs 1" || true
set +e; wait "$pid"; rc_pipe=$?; set -e
rows_before=$(grep -c -E ' (confirmed|corrected|failed)' "$d/text.out" || true)
grep -q "summary (interrupted by SIGINT after" "$d/text.out" || { echo "FAIL: no interrupted summary"; cat "$d/text.out"; exit 1; }
[ "$rows_before" -ge 1 ] || { echo "FAIL: no finished row kept"; exit 1; }
echo "text: $rows_before rows kept; $(tail -1 "$d/text.out")"

# The exit status itself (no pipe in between): 130 for SIGINT, 143 for SIGTERM.
for sig in INT TERM; do
  "$NHDIFF" verify --quick --jobs 1 > "$d/st.out" &
  pid=$!
  wait_for_rows "$d/st.out" 2 || { echo "FAIL: no row within 300 s ($sig)"; exit 1; }
  kill -"$sig" "$pid"
  set +e; wait "$pid"; rc=$?; set -e
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  [ "$rc" = "$want" ] || { echo "FAIL: SIG$sig gave exit $rc, want $want"; exit 1; }
  echo "SIG$sig: exit $rc"
done

# JSON: a complete document.
"$NHDIFF" verify --quick --jobs 1 --json > "$d/out.json" &
pid=$!
sleep 3
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
[ "$rc" = 130 ] || { echo "FAIL: --json run gave exit $rc, want 130"; exit 1; }
"$PY" - "$d/out.json" <<'PYEOF'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["interrupted"] is True, j.get("interrupted")
assert j["signal"] == "SIGINT"
n = len(j["claims"])
assert n == j["claims_finished"] < j["claims_selected"], (n, j["claims_finished"], j["claims_selected"])
s = j["summary"]
assert s["confirmed"] + s["corrected"] + s["failed"] + s["pending"] == n, (s, n)
print(f"json: complete, {n} of {j['claims_selected']} claims, interrupted")
PYEOF

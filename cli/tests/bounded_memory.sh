#!/usr/bin/env bash
# ctest simulate_bounded_memory: the peak resident memory of `nhdiff
# simulate` does not grow with --paths (the merge tree holds only nodes
# waiting for a sibling).  10^4 and 10^6 paths, --steps 1, one thread; the
# run that kept one statistics record per block grew by ~7 MB between them
# (7 bytes per path), so a 3 MB bound separates the two behaviours.
set -euo pipefail
NHDIFF="$1"
rss() {
  python3 - "$@" <<'PY'
import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
PY
}
small=$(rss "$NHDIFF" simulate wheels --paths 10000 --steps 1 --json)
large=$(rss "$NHDIFF" simulate wheels --paths 1000000 --steps 1 --json)
echo "peak RSS: 10^4 paths ${small} KB, 10^6 paths ${large} KB"
if [ $((large - small)) -ge 3072 ]; then
  echo "FAIL: peak memory grew by $((large - small)) KB with the number of paths"; exit 1
fi

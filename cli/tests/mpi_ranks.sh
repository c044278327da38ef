#!/usr/bin/env bash
# ctest simulate_mpi: `mpirun -np K nhdiff simulate` (K = 1, 2) gives
# bitwise the numbers of a plain run (mean, stderr, exploded compared as the
# exact decimal strings of the JSON); only rank 0 prints.
set -euo pipefail
NHDIFF="$1"; MPIRUN="$2"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
export OMPI_MCA_rmaps_base_oversubscribe=1
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
args=(simulate wheels --paths 20000 --steps 100 --seed 3 --times 1,2 --json)
"$NHDIFF" "${args[@]}" > "$d/plain.json"
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps([d['mean'], d['stderr'], d['exploded']]))" "$1"; }
for K in 1 2; do
  "$MPIRUN" -np "$K" "$NHDIFF" "${args[@]}" > "$d/mpi$K.json"
  n=$(grep -c '"mean"' "$d/mpi$K.json" || true)
  if [ "$n" -ne 1 ]; then echo "FAIL: $K ranks printed $n results (only rank 0 may)"; cat "$d/mpi$K.json"; exit 1; fi
  ranks=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['ranks'])" "$d/mpi$K.json")
  if [ "$ranks" -ne "$K" ]; then echo "FAIL: JSON says $ranks ranks, mpirun started $K"; exit 1; fi
  if [ "$(field "$d/plain.json")" != "$(field "$d/mpi$K.json")" ]; then
    echo "FAIL: $K ranks differ from one process"; field "$d/plain.json"; field "$d/mpi$K.json"; exit 1
  fi
  echo "mpirun -np $K: bitwise the numbers of one process"
done

#!/usr/bin/env bash
# ctest simulate_mpi_refused (builds without MPI): started as if by mpirun,
# nhdiff refuses in one line with a non-zero exit.
set -uo pipefail
err=$(OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$1" simulate wheels --paths 10 --steps 2 --json 2>&1 >/dev/null)
rc=$?
if [ $rc -eq 0 ] || [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ] || ! grep -q "without MPI" <<<"$err"; then
  echo "FAIL: rc $rc, message: $err"; exit 1
fi
echo "refused: $err"

#!/usr/bin/env bash
# The formatting check (ctest `format:clang-format`, issue 24 item 6): every
# tracked C++ file must be left unchanged by clang-format with the project's
# .clang-format.  The version is pinned, because clang-format's output moves
# between major versions: Debian bookworm's clang-format-14 (installed by
# scripts/install-deps.sh).  To fix a failure: scripts/check-format.sh --fix.
set -euo pipefail
PINNED_MAJOR=14
root="${1:-$(dirname "$0")/..}"
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; root="$(dirname "$0")/.."; fi
cd "$root"
cf=""
for c in clang-format-$PINNED_MAJOR clang-format; do
  if command -v "$c" >/dev/null 2>&1; then cf="$c"; break; fi
done
if [ -z "$cf" ]; then
  echo "check-format: clang-format-$PINNED_MAJOR not found (Debian package clang-format-$PINNED_MAJOR; scripts/install-deps.sh installs it)" >&2
  exit 1
fi
ver="$("$cf" --version)"
major="$(sed -E 's/.*version ([0-9]+)\..*/\1/' <<<"$ver")"
if [ "$major" != "$PINNED_MAJOR" ]; then
  echo "check-format: $cf is '$ver'; the check is pinned to major version $PINNED_MAJOR" >&2
  exit 1
fi
if [ -d .git ] || git rev-parse --git-dir >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o -path './build-*' -prune -o \
                         \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print | sort)
fi
if [ "$fix" = 1 ]; then
  printf '%s\0' "${files[@]}" | xargs -0 "$cf" -i --style=file
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! "$cf" --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format ($cf, version $major):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "check-format: run scripts/check-format.sh --fix" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files agree with .clang-format ($cf, version $major)"

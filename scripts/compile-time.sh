#!/usr/bin/env bash
# The compile time of a user's program (issue 21 item 5): examples/user_system.cpp
# (a Chaplygin system of the user's own through nhdiff::cli::run, with drift,
# measure and simulate) compiled against the INSTALLED package, with the flags
# the package exports (Release, and -march=native where the library was built
# native), cold (no ccache), timed by /usr/bin/time: wall seconds and peak
# resident memory of the compiler.  The link is timed apart.
#   scripts/compile-time.sh [BUILD_DIR]     (default build; make compile-time)
# Prints one line per phase and writes build/compile-time.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
[ -f "$BUILD/CMakeCache.txt" ] || { echo "compile-time: no configured build in '$BUILD'" >&2; exit 2; }
command -v /usr/bin/time >/dev/null || { echo "compile-time: /usr/bin/time not found (Debian package time)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$BUILD" --prefix "$tmp/prefix" >/dev/null
native=$(grep -E '^NHDIFF_NATIVE:BOOL=' "$BUILD/CMakeCache.txt" | cut -d= -f2)
mkdir -p "$tmp/src"
cp examples/user_system.cpp "$tmp/src/"
cat > "$tmp/src/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(user_system_timing LANGUAGES CXX)
find_package(nhdiff REQUIRED)
add_executable(user_system user_system.cpp)
target_link_libraries(user_system PRIVATE nhdiff::cli nhdiff::mechanics)
CM
flags=""
[ "$native" = "ON" ] && flags="-march=native"
cmake -S "$tmp/src" -B "$tmp/b" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$flags" \
      "-DCMAKE_CXX_COMPILER_LAUNCHER=/usr/bin/time;-f;%e %M;-a;-o;$tmp/time.txt" >/dev/null
cmake --build "$tmp/b" >/dev/null
# /usr/bin/time wraps the compile (first line) and, with the launcher on the
# link rule as well (CMake uses it for both), the link.
compile=$(sed -n 1p "$tmp/time.txt")
read -r secs kb <<<"$compile"
line="user_system.cpp against the installed package (Release$([ -n "$flags" ] && echo ", $flags")): compile ${secs} s, peak ${kb%???} MB ($(nproc) cores, $(g++ --version | head -1))"
echo "$line" | tee "$BUILD/compile-time.txt"

#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds the consumer against it.
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# Only the headers of the exported libraries: render when it was built, never
# those of the ROS backend or the viewer (programs, not package libraries).
expect() {  # expect NAME yes|no
  if [[ -d "$work/prefix/include/conav/$1" ]]; then have=yes; else have=no; fi
  if [[ $have != "$2" ]]; then
    echo "include/conav/$1 installed: $have, expected: $2" >&2
    exit 1
  fi
}
expect core yes
expect sim yes
if [[ -e "$build/src/render/libconav_render.a" ]]; then expect render yes; else expect render no; fi
expect ros no
expect viewer no
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer" "$work"

#!/usr/bin/env bash
# Runs a command with its own virtual X server: Xvfb picks a free display
# number itself (-displayfd), so tests can run in parallel. Mesa's llvmpipe
# gives the window its OpenGL context.
set -euo pipefail
if ! command -v Xvfb >/dev/null 2>&1; then
  echo "with_xvfb.sh: Xvfb not found (Debian: apt-get install xvfb; scripts/install-deps.sh installs it)" >&2
  exit 1
fi
tmp=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$tmp/display" 2>"$tmp/xvfb.log" &
xvfb=$!
cleanup() { kill "$xvfb" 2>/dev/null || true; wait "$xvfb" 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
for _ in $(seq 200); do
  [ -s "$tmp/display" ] && break
  kill -0 "$xvfb" 2>/dev/null || break
  sleep 0.05
done
display=$(head -n1 "$tmp/display" 2>/dev/null || true)
if [ -z "$display" ]; then
  echo "with_xvfb.sh: Xvfb did not start:" >&2
  cat "$tmp/xvfb.log" >&2
  exit 1
fi
export DISPLAY=":$display"
"$@"

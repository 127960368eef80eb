#!/usr/bin/env bash
# Hashes log.csv and plans.csv of the showcases and seeds 0..99 on both plants (configs/paper.yaml), one line
# each: "PLANT CASE LOG_HASH PLANS_HASH". Two binaries give the same file when a change keeps every episode
# byte for byte (the check a refactor must pass, docs/testing.md).
#   scripts/log-hashes.sh build/src/apps/conav out/hashes-new    # then: diff out/hashes-old/hashes.txt out/hashes-new/hashes.txt
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 2 ] || { echo "usage: scripts/log-hashes.sh CONAV_BINARY OUT_DIR" >&2; exit 2; }
conav=$1 out=$2
export CONAV_MODELS_DIR=${CONAV_MODELS_DIR:-$PWD/models}
mkdir -p "$out"
: > "$out/hashes.txt"
hash_run() {  # PLANT CASE ARGS...
  local plant=$1 name=$2 d="$out/run"
  shift 2
  rm -rf "$d"
  "$conav" run --config configs/paper.yaml --plant "$plant" --out "$d" "$@" >/dev/null
  echo "$plant $name $(sha256sum < "$d/log.csv" | cut -c1-16) $(sha256sum < "$d/plans.csv" | cut -c1-16)" >> "$out/hashes.txt"
}
for plant in kinematic mujoco; do
  for sc in configs/scenarios/*.yaml; do hash_run "$plant" "$(basename "$sc" .yaml)" --scenario "$sc"; done
  for s in $(seq 0 99); do hash_run "$plant" "$s" --seed "$s"; done
done
rm -rf "$out/run"
wc -l < "$out/hashes.txt"

#!/usr/bin/env bash
# Reads real twirl logs with Foxglove's own MCAP reader and protobuf decoder (Node), and
# checks the layout against them. Writes a planar, a 3D, a tendon and a tactile log with the `twirl`
# binary given as $TWIRL_BIN (default: cargo's debug build), then runs node's test runner.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="$(realpath -m "${TWIRL_BIN:-$here/../../target/debug/twirl}")"
cd "$here"
if [ ! -x "$bin" ]; then
  echo "no twirl binary at $bin (cargo build -p twirl-cli, or set TWIRL_BIN)" >&2
  exit 2
fi
npm ci --no-audit --no-fund --ignore-scripts --silent
logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
"$bin" sim --regrasps 2 --duration 3 --out "$logs/planar.mcap" --json >/dev/null
"$bin" sim --mode 3d --regrasps 1 --duration 2 --out "$logs/3d.mcap" --json >/dev/null
"$bin" sim --tendons --regrasps 1 --duration 2 --out "$logs/tendons.mcap" --json >/dev/null
"$bin" sim --tactile --regrasps 1 --duration 2 --out "$logs/tactile.mcap" --json >/dev/null
TWIRL_LOGS="$logs" node --test decode.test.mjs layout.test.mjs

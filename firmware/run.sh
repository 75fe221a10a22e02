#!/usr/bin/env bash
# Builds the Cortex-M4F harness, runs it under QEMU (mps2-an386, -icount
# shift=0) on the golden cases and checks what it prints:
# - every "torque" line matches golden.txt (an f64 host evaluation of the
#   same tick, tests/servo_golden.rs) within 1e-5 N m, component by
#   component, and every "error" line (the bad inputs) word for word;
# - the largest count over the cases is at most TICK_BUDGET;
# - the whole loop on the scheduler ran with no task failing and its
#   largest base tick is at most BASE_TICK_BUDGET.
# Needs qemu-system-arm and the thumbv7em-none-eabihf target.
set -euo pipefail
cd "$(dirname "$0")"

# Instructions for one three-finger servo tick with new set points, the
# largest over the golden cases (README.md): 1,867 measured; a change
# elsewhere in the binary moves it by up to about 40 through LTO's
# layout, hence the margin. The checked ForceServo::tick takes about
# 9,900, so a slide back to it fails here.
TICK_BUDGET=1910
# The largest base tick of the whole loop (the scheduler, the tendon
# group, and the force group's sensing, gait update, checks and tick):
# 21,120 measured.
BASE_TICK_BUDGET=21500
TOLERANCE=1e-5

cargo build --release --quiet
elf="${CARGO_TARGET_DIR:-target}/thumbv7em-none-eabihf/release/twirl-firmware"
if ! out=$(timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf"); then
  printf '%s\n' "$out"
  echo "FAIL: the firmware failed or QEMU timed out" >&2
  exit 1
fi
printf '%s\n' "$out"

# Same torque lines in the same order, numbers within TOLERANCE.
if ! paste -d '|' <(grep '^torque' <<<"$out") <(grep '^torque' golden.txt) | awk -F'|' -v tol="$TOLERANCE" '
  {
    n = split($1, a, " "); m = split($2, b, " ")
    if (n != m || a[1] != b[1] || a[2] != b[2]) { print "torque line mismatch: " $1 " vs " $2; bad = 1; next }
    for (i = 3; i <= n; i++) {
      d = a[i] - b[i]; if (d < 0) d = -d
      if (d > tol) { printf "%s %s %s vs expected %s (|diff| %.3g > %s)\n", a[1], a[2], a[i], b[i], d, tol; bad = 1 }
    }
    lines++
  }
  END { if (lines == 0) { print "no torque lines"; bad = 1 } exit bad }'; then
  echo "FAIL: torques differ from golden.txt" >&2
  exit 1
fi
if [ "$(grep -c '^torque' <<<"$out")" != "$(grep -c '^torque' golden.txt)" ]; then
  echo "FAIL: torque line count differs from golden.txt" >&2
  exit 1
fi
if ! diff <(grep '^error' <<<"$out") <(grep '^error' golden.txt); then
  echo "FAIL: the bad inputs' errors differ from golden.txt" >&2
  exit 1
fi

tick=$(sed -n 's/^instructions tick: \([0-9]*\)$/\1/p' <<<"$out")
if [ -z "$tick" ] || [ "$tick" -gt "$TICK_BUDGET" ]; then
  echo "FAIL: tick took ${tick:-?} instructions, budget $TICK_BUDGET" >&2
  exit 1
fi
if ! grep -q '^loop: [0-9]* base ticks, 0 task failures' <<<"$out"; then
  echo "FAIL: the whole loop's tasks failed" >&2
  exit 1
fi
base=$(sed -n 's/^instructions base tick largest: \([0-9]*\)$/\1/p' <<<"$out")
if [ -z "$base" ] || [ "$base" -gt "$BASE_TICK_BUDGET" ]; then
  echo "FAIL: a base tick took ${base:-?} instructions, budget $BASE_TICK_BUDGET" >&2
  exit 1
fi
cases=$(grep -c "^instructions case [0-9]*:" <<<"$out")
echo "OK: $cases cases' torques within $TOLERANCE N m of golden.txt, $(grep -c '^error' <<<"$out") errors as the host's; largest tick $tick instructions (budget $TICK_BUDGET); largest base tick $base (budget $BASE_TICK_BUDGET)"

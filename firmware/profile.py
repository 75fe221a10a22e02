#!/usr/bin/env python3
"""Where the servo tick's instructions go on the Cortex-M4F, by function.

Runs the release harness under QEMU one instruction a block
(`-singlestep -d exec,nochain`), counts every executed address inside
`ForceServo::tick_torques` and `tick::check` (`CheckedSetpoints::new`,
inlined there), and names each by the innermost function it was inlined
from (llvm-symbolizer). Prints instructions per golden case (the harness
runs each numeric case REPEATS + 1 times through the tick, and the whole
loop adds LOOP_FORCE_TICKS; REPEATS times through the checks alone; the
bad inputs' few runs are left in). Build first: firmware/run.sh.

Needs qemu-system-arm, llvm-objdump and llvm-symbolizer (Debian's `llvm`).
Usage: firmware/profile.py
"""

import collections
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ELF = os.path.join(HERE, "target/thumbv7em-none-eabihf/release/twirl-firmware")
REPEATS = 50  # src/main.rs
LOOP_FORCE_TICKS = 100  # src/main.rs: LOOP_TICKS / 3
TRACE = re.compile(r"\[[0-9a-f]+/([0-9a-f]+)/")
LABEL = re.compile(r"^([0-9a-f]{8}) <(.*)>:$")


def function_range(labels, name):
    """Start and end address of the first function whose name holds `name`."""
    for i, (start, label) in enumerate(labels):
        if name in label and not label.startswith("$"):
            for end, later in labels[i + 1 :]:
                if not later.startswith("$"):
                    return start, end
    sys.exit(f"no function {name} in {ELF}")


def main():
    with open(os.path.join(HERE, "golden.txt")) as f:
        text = f.read()
    numeric = len(re.findall(r"^torque 0:", text, re.M))
    runs = {
        "tick_torques": numeric * (REPEATS + 1) + LOOP_FORCE_TICKS,
        "twirl_firmware::tick::check": numeric * REPEATS,
    }
    counts = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "trace")
        os.mkfifo(log)
        qemu = subprocess.Popen(
            ["qemu-system-arm", "-machine", "mps2-an386", "-cpu", "cortex-m4",
             "-nographic", "-semihosting-config", "enable=on,target=native",
             "-icount", "shift=0", "-singlestep", "-d", "exec,nochain",
             "-D", log, "-kernel", ELF],
            stdout=subprocess.DEVNULL)
        with open(log, errors="replace") as trace:
            for line in trace:
                m = TRACE.search(line)
                if m:
                    counts[int(m.group(1), 16)] += 1
        qemu.wait()
    dis = subprocess.run(["llvm-objdump", "-d", "--no-show-raw-insn", "-C", ELF],
                         capture_output=True, text=True, check=True).stdout
    labels = sorted((int(m.group(1), 16), m.group(2))
                    for m in map(LABEL.match, dis.splitlines()) if m)
    for name, n_runs in runs.items():
        start, end = function_range(labels, name)
        inside = {pc: n for pc, n in counts.items() if start <= pc < end}
        pcs = sorted(inside)
        out = subprocess.run(["llvm-symbolizer", f"--obj={ELF}", "-i", "-C"],
                             input="".join(f"{pc:#x}\n" for pc in pcs),
                             capture_output=True, text=True, check=True).stdout
        by_function = collections.Counter()
        for pc, block in zip(pcs, out.strip().split("\n\n")):
            # The innermost frame of the project's own code.
            frames = block.split("\n")
            label = "glue"
            for fn, loc in zip(frames[0::2], frames[1::2]):
                if "twirl" in loc:
                    fn = re.sub(r"::h[0-9a-f]{16}$", "", fn)
                    label = fn.split("::")[-1] + " (" + loc.split("/")[-1].split(":")[0] + ")"
                    break
            by_function[label] += inside[pc]
        total = sum(by_function.values())
        print(f"{name}: {total / n_runs:.0f} instructions a call, mean over the golden cases")
        for label, n in by_function.most_common(25):
            print(f"  {n / n_runs:6.0f}  {100 * n / total:4.1f} %  {label}")


if __name__ == "__main__":
    main()

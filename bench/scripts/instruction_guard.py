#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Regression guard on the cost of a step: callgrind's instructions per particle-step.

Wall time on a shared machine moves by 10-15% from run to run, so a slowdown of a few percent
(or of 29%, as once landed unnoticed) cannot be seen in it. Callgrind's instruction count of the
same binary on the same input is deterministic. This runs `throughput` under callgrind on a few
fixed tiny blocks (collecting exactly the stepping loop, `Block::advance`: 2 warm-up steps and
the timed steps), divides by particles x steps and compares each figure with its stored bound
in bench/instruction_bounds.json:

- above bound x (1 + margin): fail, naming the scheme and the change in percent;
- below bound x (1 - margin): pass, with a note to lower the bound in the same commit (a bound
  that is left loose lets the next regression through).

The bounds hold for the Release build of CI's toolchain (Debian 12, g++ 12) without
-march=native; glibc picks its exp, log and memcpy by the CPU at run time (3% of the count), which
the margin of 3% covers. A change that makes a step more expensive on purpose updates the bound in the
commit that makes it, with the reason in the commit message: --update rewrites the file from a
measurement.

  instruction_guard.py --throughput build/bench/throughput [--bounds FILE] [--update]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

# name -> throughput arguments. Small blocks: each case runs in a few seconds under callgrind.
CASES = {
    "2d-jh1-springs": ["--dim", "2", "--particles", "10000", "--steps", "3", "--scheme", "jh1-springs"],
    "2d-elastic-fixed": ["--dim", "2", "--particles", "10000", "--steps", "3", "--scheme", "elastic-fixed"],
    "2d-elastic-sph": ["--dim", "2", "--particles", "10000", "--steps", "3", "--scheme", "elastic-sph"],
    "3d-jh1-springs": ["--dim", "3", "--particles", "1728", "--steps", "2", "--scheme", "jh1-springs"],
    "3d-elastic-sph": ["--dim", "3", "--particles", "1728", "--steps", "2", "--scheme", "elastic-sph"],
}
WARM_UP_STEPS = 2  # bench/throughput.cpp: advance(sim, 2) before the timed chunks
DEFAULT_MARGIN = 0.03


def measure(throughput, args):
    """Instructions per particle-step of one case, and the particle count."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        summary = os.path.join(tmp, "run.json")
        cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no",
               "--toggle-collect=*Block*advance*", f"--callgrind-out-file={out}", throughput,
               *args, "--repeats", "1", "--threads", "1", "--json", summary]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        run = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if run.returncode != 0:
            sys.exit(f"instruction_guard: {' '.join(cmd)} failed ({run.returncode}):\n{run.stderr}")
        with open(summary) as f:
            info = json.load(f)
        total = None
        with open(out) as f:
            for line in f:
                m = re.match(r"(summary|totals):\s+(\d+)", line)
                if m:
                    total = int(m.group(2))
        if total is None:
            sys.exit(f"instruction_guard: no instruction total in {out}")
    steps = WARM_UP_STEPS + info["steps"]
    return total / (info["particles"] * steps), info["particles"], steps


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--throughput", required=True, help="the Release build's bench/throughput")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--bounds", default=os.path.join(here, "..", "instruction_bounds.json"))
    ap.add_argument("--update", action="store_true", help="write the measured figures as bounds")
    a = ap.parse_args()

    bounds = {}
    if os.path.exists(a.bounds):
        with open(a.bounds) as f:
            bounds = json.load(f)
    cases = bounds.get("cases", {})
    margin = float(bounds.get("margin", DEFAULT_MARGIN))
    failed, measured = [], {}
    print(f"{'case':18} {'instr/particle-step':>20} {'bound':>10} {'change':>8}")
    for name, args in CASES.items():
        per, particles, steps = measure(a.throughput, args)
        measured[name] = round(per, 1)
        bound = cases.get(name)
        if bound is None:
            print(f"{name:18} {per:20.1f} {'-':>10} {'':>8}  (no bound)")
            if not a.update:
                failed.append(f"{name}: no bound stored")
            continue
        change = per / bound - 1
        verdict = ""
        if change > margin:
            verdict = "  FAIL: more expensive than its bound"
            failed.append(f"{name}: {per:.1f} instructions per particle-step, {100 * change:+.1f}% "
                          f"over the bound {bound:.1f} (margin {100 * margin:.0f}%)")
        elif change < -margin:
            verdict = "  cheaper: lower the bound (--update) in this commit"
        print(f"{name:18} {per:20.1f} {bound:10.1f} {100 * change:+7.1f}%{verdict}"
              f"  [{particles} particles, {steps} steps]")
    if a.update:
        bounds = {"about": "bench/scripts/instruction_guard.py: callgrind instructions per "
                           "particle-step of bench/throughput (Release, g++ 12, no "
                           "-march=native, one thread); update deliberately, with the reason.",
                  "margin": margin, "cases": measured}
        with open(a.bounds, "w") as f:
            json.dump(bounds, f, indent=2)
            f.write("\n")
        print(f"instruction_guard: wrote {a.bounds}")
        return 0
    if failed:
        print("instruction_guard: FAILED\n  " + "\n  ".join(failed))
        return 1
    print(f"instruction_guard: no case of {len(CASES)} over its bound by more than "
          f"{100 * margin:.0f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())

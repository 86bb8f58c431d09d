#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Nothing lost: starts a real run, sends it SIGINT or SIGTERM mid-way and requires that it
stops within seconds with exit status 128 + the signal, and leaves complete outputs: a
summary.json with "status": "interrupted" (and "completed": false) in every folder the run
reached, every CSV complete (a header and rows of equal length), no temporary file left, and
every VTK frame the .pvd lists present (tests/observe/check_outputs.py then reads them back).
Standard library only.

usage: kill_run.py --signal INT|TERM --after SECONDS --out DIR -- PROGRAM ARGS...
"""
import argparse
import csv
import json
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--signal", choices=["INT", "TERM"], required=True)
    ap.add_argument("--after", type=float, required=True, help="seconds after the start")
    ap.add_argument("--out", required=True)
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    out = pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    sig = getattr(signal, "SIG" + a.signal)
    p = subprocess.Popen(cmd + ["--out", str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    time.sleep(a.after)
    if p.poll() is not None:
        sys.exit(f"FAIL: the run ended (exit {p.returncode}) before the signal: lengthen it\n"
                 f"{p.stdout.read()[-1500:]}")
    p.send_signal(sig)
    t0 = time.monotonic()
    try:
        text, _ = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        sys.exit("FAIL: still running 30 s after the signal")
    waited = time.monotonic() - t0
    if p.returncode != 128 + sig:
        sys.exit(f"FAIL: exit status {p.returncode}, expected {128 + sig}\n{text[-1500:]}")
    if "interrupted by signal" not in text:
        sys.exit(f"FAIL: the run did not say it was interrupted\n{text[-1500:]}")
    summaries = sorted(out.rglob("summary.json"))
    if not summaries:
        sys.exit(f"FAIL: no summary.json under {out}\n{text[-1500:]}")
    for s in summaries:
        j = json.loads(s.read_text())
        if j.get("status") != "interrupted" or j.get("completed") is not False:
            sys.exit(f"FAIL: {s}: status {j.get('status')!r}, completed {j.get('completed')!r}")
        if not re.search(r"interrupted by signal \d+ at t = ", j.get("health_failure") or ""):
            sys.exit(f"FAIL: {s}: health_failure {j.get('health_failure')!r}")
    left = [p.name for p in out.rglob("*.tmp")]
    if left:
        sys.exit(f"FAIL: temporary files left: {left}")
    rows = 0
    for c in sorted(out.rglob("*.csv")):
        with open(c, newline="") as f:
            table = list(csv.reader(f))
        if not table or any(len(r) != len(table[0]) for r in table):
            sys.exit(f"FAIL: {c} is incomplete")
        rows += len(table) - 1
    frames = 0
    for pvd in sorted(out.rglob("*.pvd")):
        for f in re.findall(r'file="([^"]+)"', pvd.read_text()):
            if not (pvd.parent / f).is_file():
                sys.exit(f"FAIL: {pvd} lists {f}, which is not there")
            frames += 1
    print(f"interrupted by SIG{a.signal} after {a.after} s: stopped in {waited:.2f} s, "
          f"{len(summaries)} summaries 'interrupted', {rows} CSV rows, {frames} VTK frames listed")


if __name__ == "__main__":
    main()

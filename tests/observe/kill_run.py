#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Nothing lost: starts a real run, sends it SIGINT or SIGTERM mid-way and requires that it
stops within seconds with exit status 128 + the signal, and leaves complete outputs: a
summary.json with "status": "interrupted" (and "completed": false) in every folder the run
reached, every CSV complete (a header and rows of equal length), no temporary file left, and
every VTK frame the .pvd lists present (tests/observe/check_outputs.py then reads them back).
With --health-failure instead of a signal the run must be stopped by the health check: exit
status 3, "status": "failed" with the check's message, the same complete outputs, and the
summary's last good snapshot a frame that is there. Standard library only.

usage: kill_run.py --signal INT|TERM --after SECONDS --out DIR -- PROGRAM ARGS...
       kill_run.py --health-failure --out DIR -- PROGRAM ARGS...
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
    how = ap.add_mutually_exclusive_group(required=True)
    how.add_argument("--signal", choices=["INT", "TERM"])
    how.add_argument("--health-failure", action="store_true",
                     help="the arguments make the health check stop the run")
    ap.add_argument("--after", type=float, default=2.0, help="seconds after the start")
    ap.add_argument("--out", required=True)
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    out = pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.Popen(cmd + ["--out", str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    if a.health_failure:
        try:
            text, _ = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            sys.exit("FAIL: still running after 60 s: the health check did not stop it")
        waited, expected = 0.0, 3
        status, said = "failed", r"health check failed at step \d+ \(t = "
    else:
        sig = getattr(signal, "SIG" + a.signal)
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
        waited, expected = time.monotonic() - t0, 128 + sig
        status, said = "interrupted", r"interrupted by signal \d+ at t = "
    if p.returncode != expected:
        sys.exit(f"FAIL: exit status {p.returncode}, expected {expected}\n{text[-1500:]}")
    if not re.search(said, text):
        sys.exit(f"FAIL: the run did not say why it stopped\n{text[-1500:]}")
    summaries = sorted(out.rglob("summary.json"))
    if not summaries:
        sys.exit(f"FAIL: no summary.json under {out}\n{text[-1500:]}")
    for s in summaries:
        j = json.loads(s.read_text())
        if j.get("status") != status or j.get("completed") is not False:
            sys.exit(f"FAIL: {s}: status {j.get('status')!r}, completed {j.get('completed')!r}")
        if not re.search(said, j.get("health_failure") or ""):
            sys.exit(f"FAIL: {s}: health_failure {j.get('health_failure')!r}")
        if a.health_failure:
            good = (j.get("recovery") or {}).get("last_good_snapshot")
            if not good or not (s.parent / good).is_file():
                sys.exit(f"FAIL: {s}: last good snapshot {good!r} is not in the folder")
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
    why = "stopped by the health check" if a.health_failure else (
        f"interrupted by SIG{a.signal} after {a.after} s: stopped in {waited:.2f} s")
    print(f"{why}, {len(summaries)} summaries '{status}', {rows} CSV rows, {frames} VTK frames "
          f"listed")


if __name__ == "__main__":
    main()

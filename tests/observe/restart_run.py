#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Checkpoint and restart of a real run: the run stopped by SIGTERM and restarted from the
checkpoint it wrote when it stopped equals the uninterrupted run bit for bit.

1. full: PROGRAM ARGS --out DIR/full (ARGS hold --checkpoint-every and --threads 1);
2. cut: the same into DIR/cut, stopped by SIGTERM as soon as its first checkpoint is there: it
   must exit with 143, say "interrupted" in its summary and leave a newer checkpoint (the one
   written at the stop);
3. restart: the same with --restart <the newest checkpoint> into DIR/cut;
4. every output of DIR/full (CSV, VTK frames, .pvd, scene.json) is in DIR/cut, byte for byte;
   the summaries are equal but for the wall time, the throughput and the checkpoint record.
A corrupted copy of the checkpoint is then refused with exit status 2 and the word "checksum".
Standard library only.

usage: restart_run.py --out DIR -- PROGRAM ARGS...
"""
import argparse
import json
import pathlib
import shutil
import signal
import subprocess
import sys
import time

TIMING = {"wall_time_s", "particle_steps_per_s", "recovery"}


def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in TIMING}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


def run(cmd, what):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {what} exited with {p.returncode}\n{p.stdout[-2000:]}")
    return p.stdout


def checkpoints(folder):
    return sorted(folder.rglob("checkpoint-*.bin"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    out = pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    full, cut = out / "full", out / "cut"
    t0 = time.monotonic()
    run(cmd + ["--out", str(full)], "the uninterrupted run")
    t_full = time.monotonic() - t0

    p = subprocess.Popen(cmd + ["--out", str(cut)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    while not checkpoints(cut):
        if p.poll() is not None:
            sys.exit(f"FAIL: the run ended (exit {p.returncode}) before its first checkpoint: "
                     f"lengthen it or checkpoint sooner\n{p.stdout.read()[-1500:]}")
        time.sleep(0.02)
    first = checkpoints(cut)[0]
    p.send_signal(signal.SIGTERM)
    try:
        text, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        sys.exit("FAIL: still running 60 s after SIGTERM")
    if p.returncode != 128 + signal.SIGTERM:
        sys.exit(f"FAIL: the stopped run exited with {p.returncode} (the run may have ended "
                 f"before the signal: lengthen it)\n{text[-1500:]}")
    for s in cut.rglob("summary.json"):
        if json.loads(s.read_text()).get("status") != "interrupted":
            sys.exit(f"FAIL: {s} does not say interrupted")
    newest = checkpoints(cut)[-1]
    if newest == first:
        sys.exit(f"FAIL: no checkpoint written at the stop (only {first.name})")

    broken = out / "corrupted.bin"
    data = bytearray(newest.read_bytes())
    data[len(data) // 2] ^= 0x01
    broken.write_bytes(bytes(data))
    q = subprocess.run(cmd + ["--out", str(out / "refused"), "--restart", str(broken)],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if q.returncode != 2 or "checksum" not in q.stdout:
        sys.exit(f"FAIL: a corrupted checkpoint gave exit {q.returncode}, expected 2 and a "
                 f"checksum message\n{q.stdout[-1500:]}")

    t0 = time.monotonic()
    run(cmd + ["--out", str(cut), "--restart", str(newest)], "the restarted run")
    t_rest = time.monotonic() - t0

    compared = 0
    for f in sorted(full.rglob("*")):
        if not f.is_file() or f.name == "run.json" or f.name.startswith("checkpoint-"):
            continue
        rel = f.relative_to(full)
        g = cut / rel
        if not g.is_file():
            sys.exit(f"FAIL: {rel} is missing after the restart")
        if f.name == "summary.json":
            if strip(json.loads(f.read_text())) != strip(json.loads(g.read_text())):
                sys.exit(f"FAIL: {rel} differs beyond the timings")
        elif f.read_bytes() != g.read_bytes():
            sys.exit(f"FAIL: {rel} differs from the uninterrupted run's")
        compared += 1
    print(f"stopped after {first.name}, restarted from {newest.name}: {compared} files equal to "
          f"the uninterrupted run's (full run {t_full:.1f} s, restart {t_rest:.1f} s); a "
          f"corrupted checkpoint refused")


if __name__ == "__main__":
    main()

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

With --ranks N (N > 1) the command is an MPI launch (mpirun -np N ... PROGRAM ARGS): every rank
writes its own file of each checkpoint (checkpoint-<step>.rank<q>-of-<N>.bin), all at the same
step, the stop included. SIGTERM goes to one rank's process only (the program under the
launcher with the lowest pid): every rank must stop after the same step all the same. mpirun's
exit status after the stop is only required to be non-zero (it reports its ranks' 143 as its
own 1), and the corrupted copy is one rank's file in a copy of the whole set.

usage: restart_run.py --out DIR [--ranks N] -- PROGRAM ARGS...
"""
import argparse
import json
import os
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


def rank_process(launcher_pid, program):
    """The pid of the lowest-numbered process running `program` below `launcher_pid`."""
    parent = {}
    for d in pathlib.Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
                parent[int(d.name)] = int(stat[stat.rindex(")") + 2:].split()[1])
            except (OSError, ValueError):
                pass
    found = []
    for pid in parent:
        q = pid
        while q in parent and q != launcher_pid and q > 1:
            q = parent[q]
        if q != launcher_pid or pid == launcher_pid:
            continue
        try:
            argv0 = (pathlib.Path("/proc") / str(pid) / "cmdline").read_bytes().split(b"\0")[0]
        except OSError:
            continue
        if argv0.decode(errors="replace").endswith(program):
            found.append(pid)
    return min(found) if found else None


def checkpoints(folder):
    return sorted(folder.rglob("checkpoint-*.bin"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--ranks", type=int, default=1)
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
    if a.ranks > 1:
        program = next(pathlib.Path(c).name for c in cmd[1:]
                       if pathlib.Path(c).is_file() and os.access(c, os.X_OK))
        target = rank_process(p.pid, program)
        if target is None:
            sys.exit(f"FAIL: no process of {program} under the launcher")
        os.kill(target, signal.SIGTERM)
    else:
        p.send_signal(signal.SIGTERM)
    try:
        text, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        sys.exit("FAIL: still running 60 s after SIGTERM")
    stopped_ok = p.returncode != 0 if a.ranks > 1 else p.returncode == 128 + signal.SIGTERM
    if not stopped_ok:
        sys.exit(f"FAIL: the stopped run exited with {p.returncode} (the run may have ended "
                 f"before the signal: lengthen it)\n{text[-1500:]}")
    for s in cut.rglob("summary.json"):
        if json.loads(s.read_text()).get("status") != "interrupted":
            sys.exit(f"FAIL: {s} does not say interrupted")
    newest = checkpoints(cut)[-1]
    if a.ranks > 1:
        # The newest checkpoint's set: a file of every rank, at the same step.
        step = newest.name.split(".")[0]
        files = sorted(newest.parent.glob(step + ".rank*-of-*.bin"))
        want = [f"{step}.rank{q}-of-{a.ranks}.bin" for q in range(a.ranks)]
        if [f.name for f in files] != want:
            sys.exit(f"FAIL: the checkpoint at the stop is {[f.name for f in files]}, expected "
                     f"one file a rank {want}")
        first_step = first.name.split(".")[0]
        if step == first_step:
            sys.exit(f"FAIL: no checkpoint written at the stop (only {first_step})")
    elif newest == first:
        sys.exit(f"FAIL: no checkpoint written at the stop (only {first.name})")

    if a.ranks > 1:  # a copy of the set with rank 0's file corrupted
        broken = out / "corrupted.rank0-of-{}.bin".format(a.ranks)
        for q, f in enumerate(files):
            data = bytearray(f.read_bytes())
            if q == 0:
                data[len(data) // 2] ^= 0x01
            (out / f"corrupted.rank{q}-of-{a.ranks}.bin").write_bytes(bytes(data))
    else:
        broken = out / "corrupted.bin"
        data = bytearray(newest.read_bytes())
        data[len(data) // 2] ^= 0x01
        broken.write_bytes(bytes(data))
    q = subprocess.run(cmd + ["--out", str(out / "refused"), "--restart", str(broken)],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    refused = q.returncode != 0 if a.ranks > 1 else q.returncode == 2
    if not refused or "checksum" not in q.stdout:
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
    print(f"{a.ranks} rank(s): stopped after {first.name}, restarted from {newest.name}: "
          f"{compared} files equal to "
          f"the uninterrupted run's (full run {t_full:.1f} s, restart {t_rest:.1f} s); a "
          f"corrupted checkpoint refused")


if __name__ == "__main__":
    main()

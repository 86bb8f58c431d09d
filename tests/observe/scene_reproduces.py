#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A scene file reproduces its example: runs the case program with ARGS and shatter_run with the
scene and the same ARGS, each into its own folder, and requires the same outputs. Every file of
one folder must be in the other; CSV, VTK and scene.json files equal byte for byte; summary.json
equal but for the wall time and the throughput; run.json equal in its options (the command lines
differ by --scene). Standard library only.

usage: scene_reproduces.py --program P --runner shatter_run --scene S --out DIR -- ARGS...
"""
import argparse
import json
import pathlib
import shutil
import subprocess
import sys

TIMING = {"wall_time_s", "particle_steps_per_s"}
# run.json options that name the run rather than the scene: the scene file and the folder.
RUN_CHOICES = {"scene", "out"}


def normalised(options):
    """run.json's options without the run's own choices, number lists ("2e-6,12e-6", as a scene's
    ["2 us", "12 us"] arrives as "2e-06,1.2e-05") as lists of numbers."""
    out = {}
    for k, v in options.items():
        if k in RUN_CHOICES:
            continue
        if isinstance(v, str) and "," in v:
            try:
                v = [float(x) for x in v.split(",")]
            except ValueError:
                pass
        out[k] = v
    return out


def strip_timing(v):
    if isinstance(v, dict):
        return {k: strip_timing(x) for k, x in v.items() if k not in TIMING}
    if isinstance(v, list):
        return [strip_timing(x) for x in v]
    return v


def files(root):
    return sorted(p.relative_to(root) for p in root.rglob("*") if p.is_file())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--program", required=True)
    ap.add_argument("--runner", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("args", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    extra = a.args[1:] if a.args[:1] == ["--"] else a.args
    out = pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    direct, scene = out / "program", out / "shatter_run"
    for cmd in ([a.program, *extra, "--out", str(direct)],
                [a.runner, a.scene, *extra, "--out", str(scene)]):
        print("running:", " ".join(cmd), flush=True)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL: {cmd[0]} exited {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    fa, fb = files(direct), files(scene)
    if fa != fb:
        sys.exit(f"FAIL: the folders differ: only by the program {sorted(set(fa) - set(fb))}, "
                 f"only by shatter_run {sorted(set(fb) - set(fa))}")
    compared = 0
    for rel in fa:
        pa, pb = direct / rel, scene / rel
        if rel.name == "run.json":
            ja, jb = json.loads(pa.read_text()), json.loads(pb.read_text())
            oa, ob = normalised(ja["options"]), normalised(jb["options"])
            if oa != ob:
                diff = {k: (oa.get(k), ob.get(k)) for k in set(oa) | set(ob) if oa.get(k) != ob.get(k)}
                sys.exit(f"FAIL: {rel}: options differ (program, shatter_run): {diff}")
            if jb["scene_file"] is None or ja["scene_file"] is not None:
                sys.exit(f"FAIL: {rel}: scene_file {ja['scene_file']!r} / {jb['scene_file']!r}")
        elif rel.name == "summary.json":
            if strip_timing(json.loads(pa.read_text())) != strip_timing(json.loads(pb.read_text())):
                sys.exit(f"FAIL: {rel} differs beyond the timings")
        elif pa.read_bytes() != pb.read_bytes():
            detail = ""
            if rel.suffix in (".csv", ".json"):
                la, lb = pa.read_text().splitlines(), pb.read_text().splitlines()
                k = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
                detail = (f" at line {k + 1}:\n  program:     {la[k] if k < len(la) else '(end)'}"
                          f"\n  shatter_run: {lb[k] if k < len(lb) else '(end)'}")
            sys.exit(f"FAIL: {rel} differs{detail}")
        compared += 1
    if compared == 0 or not any(r.suffix == ".csv" for r in fa):
        sys.exit("FAIL: no outputs to compare")
    print(f"scene reproduces the program: {compared} files equal "
          f"({sum(r.suffix == '.csv' for r in fa)} CSV, {sum(r.suffix == '.vtp' for r in fa)} VTK)")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Mutation harness: applies each single-line mutant of tests/mutants/mutants.tsv to a scratch
copy of the repository, builds only the test targets listed for it, runs them and reports which
test cases caught it. Exits 1 if any mutant survives, 2 if the harness itself could not run
(a mutant's text not found exactly once, a mutant that does not compile, a baseline failure).

  /usr/bin/python3 tests/mutants/run.py            # every mutant (--all)
  /usr/bin/python3 tests/mutants/run.py --subset ci  # the short CI subset (cheap targets)
  /usr/bin/python3 tests/mutants/run.py --only spin-sign --only elastic-G

Standard library only. The scratch copy (git-tracked and untracked-but-not-ignored files) and
one scratch build directory inside it are kept between runs under --scratch (default: a folder
in the system temporary directory named after the repository path), so ccache and make keep
unaffected objects cheap. The working tree is never modified.
"""
import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "tests", "mutants", "mutants.tsv")

# Mutants whose catching targets are cheap to build and run (test_material and test_sph only,
# each under a second to run): two the original suite missed (the spin sign, the viscosity's
# sound speed), a spring factor in the force pass and a strength envelope.
CI_SUBSET = ["spin-sign", "visc-sound-speed", "pass2-spring", "jh1-intact"]


def load(path):
    mutants = []
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        if not line.strip() or line.startswith("#"):
            continue
        f = line.rstrip("\n").split("\t")
        if len(f) != 6:
            sys.exit(f"{path}:{n}: expected 6 tab-separated fields, got {len(f)}")
        mid, file, orig, repl, targets, desc = f
        mutants.append(dict(id=mid, file=file, orig=orig, repl=repl, targets=targets.split(),
                            desc=desc))
    ids = [m["id"] for m in mutants]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        sys.exit(f"{path}: duplicate mutant ids {sorted(dup)}")
    return mutants


def run(cmd, cwd=None, log=None, timeout=None):
    t0 = time.time()
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=timeout)
    if log:
        with open(log, "a", encoding="utf-8") as fh:
            fh.write(f"$ {' '.join(cmd)}  ({time.time() - t0:.1f} s, rc {p.returncode})\n")
            fh.write(p.stdout)
    return p


def sync_tree(dst):
    """Copies the repository's files (tracked, and untracked but not ignored) into dst, touching
    only files whose content changed so that make does not rebuild the rest."""
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, stdout=subprocess.PIPE, check=True).stdout.split(b"\0")
    for rel in (f.decode() for f in files if f):
        src = os.path.join(ROOT, rel)
        if not os.path.isfile(src):
            continue  # deleted in the working tree
        out = os.path.join(dst, rel)
        data = open(src, "rb").read()
        if os.path.isfile(out) and open(out, "rb").read() == data:
            continue
        os.makedirs(os.path.dirname(out), exist_ok=True)
        with open(out, "wb") as fh:
            fh.write(data)
        shutil.copymode(src, out)


def failing_cases(binary, workdir, timeout):
    """Runs a Catch2 binary; returns (passed, [failing test case names or a crash note])."""
    report = os.path.join(workdir, os.path.basename(binary) + ".xml")
    if os.path.exists(report):
        os.remove(report)
    try:
        p = subprocess.run([binary, "-r", "junit", "-o", report], cwd=workdir,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, [f"timeout after {timeout} s"]
    names = []
    try:
        for tc in ET.parse(report).getroot().iter("testcase"):
            if tc.find("failure") is not None or tc.find("error") is not None:
                name = tc.get("name", "?")
                if name not in names:
                    names.append(name)
    except (ET.ParseError, FileNotFoundError):
        pass
    if p.returncode != 0 and not names:
        names.append(f"crashed or aborted (exit {p.returncode})")
    return p.returncode == 0, names


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--all", action="store_true", help="every mutant (default)")
    g.add_argument("--subset", choices=["ci"], help="a short fixed subset")
    g.add_argument("--only", action="append", metavar="ID", help="this mutant (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--scratch", help="scratch folder (kept between runs)")
    ap.add_argument("--jobs", "-j", type=int, default=2, help="build jobs (default 2)")
    ap.add_argument("--timeout", type=int, default=900, help="seconds per test binary run")
    args = ap.parse_args()

    mutants = load(DATA)
    if args.list:
        for m in mutants:
            print(f"{m['id']:22} {m['file']:52} {' '.join(m['targets']):28} {m['desc']}")
        return 0
    if args.subset == "ci":
        chosen = [m for m in mutants if m["id"] in CI_SUBSET]
    elif args.only:
        unknown = set(args.only) - {m["id"] for m in mutants}
        if unknown:
            sys.exit(f"unknown mutant ids: {sorted(unknown)}")
        chosen = [m for m in mutants if m["id"] in args.only]
    else:
        chosen = mutants

    scratch = args.scratch or os.path.join(
        tempfile.gettempdir(),
        "shatter-mutants-" + hashlib.sha1(ROOT.encode()).hexdigest()[:10])
    # The build folder inside the copy, as a clone's build/ is inside the clone: ccache hashes
    # paths relative to the compiler's working folder (CCACHE_BASEDIR, CMakeLists.txt), so the
    # baseline then takes the Release build's objects. Beside the copy (scratch/build), every
    # path was ../../src/..., no object matched, and CI's baseline compiled test_sph and
    # test_material again: 119 s of the stage's 356 s (2026-12-25).
    src = os.path.join(scratch, "src")
    build = os.path.join(src, "build")
    log = os.path.join(scratch, "log.txt")
    os.makedirs(src, exist_ok=True)
    open(log, "w").close()
    print(f"mutants: {len(chosen)} of {len(mutants)}; scratch {scratch} (log: {log})", flush=True)
    sync_tree(src)

    # Every mutant's text must be found exactly once before anything is built.
    bad = []
    for m in chosen:
        path = os.path.join(src, m["file"])
        n = open(path, encoding="utf-8").read().count(m["orig"]) if os.path.isfile(path) else -1
        if n != 1:
            bad.append(f"  {m['id']}: {m['file']}: original text found {n} times"
                       if n >= 0 else f"  {m['id']}: {m['file']}: no such file")
    if bad:
        print("mutant text not found exactly once (update tests/mutants/mutants.tsv):")
        print("\n".join(bad))
        return 2

    if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
        p = run(["cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                 "-DSHATTER_BUILD_EXAMPLES=OFF", "-DSHATTER_BUILD_BENCH=OFF"], log=log)
        if p.returncode != 0:
            print(p.stdout[-3000:])
            return 2
    targets = sorted({t for m in chosen for t in m["targets"]})
    tests_dir = os.path.join(build, "tests")

    def build_targets(ts):
        return run(["cmake", "--build", build, f"-j{args.jobs}", "--target", *ts], log=log)

    # Baseline: the unmutated suite must build and pass, or no mutant result means anything.
    t0 = time.time()
    p = build_targets(targets)
    if p.returncode != 0:
        print("baseline build failed:\n" + p.stdout[-3000:])
        return 2
    for t in targets:
        ok, names = failing_cases(os.path.join(tests_dir, t), tests_dir, args.timeout)
        if not ok:
            print(f"baseline {t} fails without any mutant: {names}")
            return 2
    print(f"baseline: {' '.join(targets)} build and pass ({time.time() - t0:.0f} s)", flush=True)

    rows, survived, invalid = [], [], []
    for k, m in enumerate(chosen, 1):
        t0 = time.time()
        path = os.path.join(src, m["file"])
        original = open(path, encoding="utf-8").read()
        try:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(original.replace(m["orig"], m["repl"], 1))
            p = build_targets(m["targets"])
            if p.returncode != 0:
                invalid.append(m["id"])
                caught = "INVALID: does not compile (see log)"
            else:
                found = []
                for t in m["targets"]:
                    _, names = failing_cases(os.path.join(tests_dir, t), tests_dir, args.timeout)
                    found += [f"{t}: {n}" for n in names]
                if found:
                    caught = "; ".join(found)
                else:
                    survived.append(m["id"])
                    caught = "SURVIVED"
        finally:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(original)
        rows.append((m["id"], m["file"], caught))
        print(f"[{k}/{len(chosen)}] {m['id']}: {caught} ({time.time() - t0:.0f} s)", flush=True)

    print("\n| mutant | file | caught by (failing test cases) |\n| --- | --- | --- |")
    for mid, file, caught in rows:
        print(f"| {mid} | {file} | {caught} |")
    print(f"\n{len(rows) - len(survived) - len(invalid)} of {len(rows)} mutants caught"
          + (f"; survived: {', '.join(survived)}" if survived else "")
          + (f"; invalid: {', '.join(invalid)}" if invalid else ""))
    if invalid:
        return 2
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())

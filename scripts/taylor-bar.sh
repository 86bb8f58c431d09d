#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Set up a Debian 12 machine, build the Taylor-bar example (Release), run the Taylor impact of
# impact-cases.md §4 T1 (42CrMo4, 32.4 x 6.4 mm at 287 m/s onto a rigid frictionless wall, to
# 80 us; axisymmetric at 0.2 mm: about 40 s on 2 cores with the build) and plot it. Extra
# arguments go to the example, e.g.
#   bash scripts/taylor-bar.sh --formulation 3d --spacing 0.4e-3   (see --help)
# Exit status: the example's (3 when the health check stopped the run; its outputs up to the
# failure are written and plotted).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

source scripts/example-lib.sh
exe=build/examples/taylor_bar/taylor_bar
for a in "$@"; do
  case "$a" in
    -h | --help)
      sed -n '3,9p' "$0" | sed 's/^# \{0,1\}//'
      [ -x "$exe" ] && exec "$exe" --help
      exit 0
      ;;
  esac
done
build_example taylor_bar
split_args "$exe" out/taylor_bar "$@"
rc=0
"$exe" "${args[@]}" --out "$out" || rc=$?
if [ -f "$out/summary.json" ]; then
  # Debian's matplotlib is installed for the system interpreter, not whichever python3 is first.
  /usr/bin/python3 examples/taylor_bar/plot.py "$out"
  abs=$(cd "$out" && pwd)
  echo
  echo "taylor-bar outputs:"
  echo "  summary           $abs/summary.json  (final length, face diameter, reference and tolerance)"
  echo "  profile           $abs/profile.png  (data: profile.csv, particles_end.csv)"
  echo "  length            $abs/length.png  (data: length.csv)"
  echo "  energies          $abs/energies.png  (data: energies.csv, J, whole bar)"
  echo "  VTK snapshots     $abs/taylor_bar.pvd  (open in ParaView)"
fi
exit "$rc"

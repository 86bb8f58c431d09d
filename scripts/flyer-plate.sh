#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's first command: set up a Debian 12 machine, build the flyer-plate example
# (Release), run the chapter's spall test with damage on and with damage off (figs. 7.11-7.12),
# and plot both free-surface velocities over the exact elastic pulse, and the damage fields.
# Extra arguments go to both runs, e.g.  bash scripts/flyer-plate.sh --dim 1 --end-time 2e-6
# (with --damage or --material elastic given, only that one run is made).
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: bash scripts/flyer-plate.sh [--out DIR] [OPTIONS OF flyer_plate...]

The chapter's flyer-plate spall test (section 7.4, figs. 7.10-7.12): a 3.128 mm SiC flyer hits
a 6.256 mm SiC target, 50 mm wide, at 148 m/s; JH-1 of table 7.1 with pseudo-springs, 2D plane
strain, spacing 0.1955 mm (12,288 particles), to 3.5 us: a few seconds per run.

What it does:
  1. installs the missing Debian 12 packages (scripts/setup-debian.sh; apt only when needed),
  2. configures and builds the flyer_plate example (Release, in build/),
  3. runs it with damage on (into DIR, default out/flyer_plate) and off (DIR_no_damage),
  4. plots both (examples/flyer_plate/plot.py): DIR/free_surface_velocity.png, DIR/damage.png.

Every other argument goes to both runs, e.g. --dim 1|2|3, --spacing 0.4e-3, --end-time 2e-6,
--material PRESET, --flyer-material, --target-material (SI units). With --damage or
--material elastic only that one run is made. The example's own options, once it is built:
  build/examples/flyer_plate/flyer_plate --help
EOF
}
for a in "$@"; do
  case "$a" in -h | --help) usage; exit 0 ;; esac
done
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --target flyer_plate -j"$(nproc)"

exe=build/examples/flyer_plate/flyer_plate
out=out/flyer_plate
# Take --out out of the arguments (each run gets its own folder); the rest goes to both runs.
in=("$@") args=() single=0
for ((k = 0; k < ${#in[@]}; ++k)); do
  case "${in[k]}" in
    --out) out=${in[k + 1]:-$out}; k=$((k + 1)); continue ;;
    --out=*) out=${in[k]#--out=}; continue ;;
    --damage | --damage=* | --material=elastic) single=1 ;;
    --material) [ "${in[k + 1]:-}" = elastic ] && single=1 ;;
  esac
  args+=("${in[k]}")
done
"$exe" "${args[@]}" --out "$out"
dirs=("$out")
if [ "$single" = 0 ]; then
  # The same run without the failure algorithm (no damage, no tensile limit, no spring breaks).
  "$exe" "${args[@]}" --out "${out}_no_damage" --damage off
  dirs+=("${out}_no_damage")
fi
# Debian's matplotlib is installed for the system interpreter, not whichever python3 is first.
/usr/bin/python3 examples/flyer_plate/plot.py "${dirs[@]}"

abs=$(cd "$out" && pwd)
echo
echo "flyer-plate outputs:"
echo "  velocity history  $abs/free_surface_velocity.csv  (exact pulse: exact_elastic.csv)"
echo "  plots             $abs/free_surface_velocity.png (damage on and off), $abs/damage.png"
echo "  damage field      $abs/final_state.csv"
[ "$single" = 1 ] || echo "  without damage    ${abs}_no_damage/"
echo "  energies          $abs/energies.csv"
echo "  summary           $abs/summary.json"
echo "  VTK snapshots     $abs/flyer_plate.pvd  (open in ParaView; frames flyer_plate_*.vtp)"

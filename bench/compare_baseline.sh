#!/usr/bin/env bash
# fjord bench against stock LAMMPS/LIGGGHTS on the shared 1363-element scene,
# back to back on this machine. Needs ../shared (beside the checkout) and a
# built build/fjord (FJORD=path for another). Prints fjord's 1- and 2-thread lines, the stock lines and
# the ratio of fjord (2 threads) to the best stock median.
#   bench/compare_baseline.sh                  # contacts only: fjord 3x per thread count + stock variants
#   BONDED=1 bench/compare_baseline.sh         # with the file's 2275 bonds as 2 m sea ice
#   STEPS=200000 REPEATS=5 bench/compare_baseline.sh
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
shared="$top/../shared"
scene="$shared/data/fjordbond_lgberg_mbtr0_dmax10.init"
[ -f "$scene" ] || { echo "error: $scene not found (../shared is beside the checkout in CI)"; exit 1; }
REPEATS=${REPEATS:-3}
if [ "${BONDED:-0}" = 1 ]; then
  # fjord's plate bonds at 2 m sea ice need dt <= 0.63 ms (its stable step, used here);
  # the stock codes run unbreakable harmonic springs at dt = 0.002 s.
  STEPS=${STEPS:-20000}
  fjord_args=(--set melange.sea_ice.thickness_m=2)
  variants='^lammps_bonded_bin_(1|2)rank|^liggghts_bonded_bin_2rank|^lammps_quiet_bonded_bin_2rank'
else
  # Same time step as the stock decks (dt = 0.002 s), so both rebuild their lists alike.
  STEPS=${STEPS:-100000}
  fjord_args=(--set melange.dt_s=0.002)
  variants='^lammps_hertzhist_bin_1rank|^liggghts_bin_2rank|^lammps_quiet_bin_1rank|^lammps_quiet_bin_2rank'
fi
fjord_line() { "${FJORD:-$top/build/fjord}" bench --scene "$scene" --threads "$1" --steps "$STEPS" "${fjord_args[@]}"; }
best() { tr ' ' '\n' | sed -n 's/^particle_steps_per_s=//p' | sort -g | tail -1; }

declare -A fjord_best
for t in 1 2; do
  lines=$(for _ in $(seq "$REPEATS"); do fjord_line "$t"; done)
  echo "$lines" | sed "s/^/fjord_${t}thread /"
  fjord_best[$t]=$(echo "$lines" | best)
done
stock=$(REPEATS=$REPEATS VARIANTS="$variants" "$shared/baseline/run_baseline.sh" 2>/dev/null | grep particle_steps_per_s)
echo "$stock"
stock_best=$(echo "$stock" | awk '{for (i = 1; i <= NF; ++i) if ($i ~ /^particle_steps_per_s=/) {sub(/.*=/, "", $i); print $i}}' | sort -g | tail -1)
awk -v f1="${fjord_best[1]}" -v f2="${fjord_best[2]}" -v s="$stock_best" 'BEGIN {
  printf "fjord best 1 thread %.3g, 2 threads %.3g particle-steps/s; best stock median %.3g; ratio (2 threads) %.1fx, (1 thread) %.1fx\n", f1, f2, s, f2 / s, f1 / s }'

#!/usr/bin/env bash
# The GPU runs of this folder (2026-12-21), one part per device call (each under 600 s):
#   (as changed after the two calls, for the next session: a throughput stage first, no --quiet)
#   bash gpu_session.sh c OUT   the ship study in the deep flume (issue 14 item 4), 20 s runs:
#                               the 12 ships at dx 0.02 in one batch (WITH_FINE=1: then case 2 at
#                               H 0.5 at dx 0.01; not run for want of device time) (the first call, with cases 1-3 at H 0.5 and 0.625 at dx 0.01
#                               in batches of 3 and health stops, is in results_c_first/)
#   bash gpu_session.sh d OUT   the drying-wall floor at the paper's resolution (issue 16 item 3):
#                               omega 1 and 3.75 (the sweep's failing frequencies), both variants
# The commands run from the repository root (benchmarks/session.sh); OUT gets results_<part>.tgz.
# SMOKE=1 runs part c's commands at tiny sizes on the CPU.
part=${1:?"part: c or d"}
. "$(dirname "$0")/../../../benchmarks/session.sh" "${2:?OUT folder}"
if [ "${SMOKE:-0}" = 1 ]; then
  D2=0.02; D1=0.02; TE="--t-end 0.004 --output-dt 0.002"
else
  D2=0.02; D1=0.01; TE="--t-end 20"
fi
if [ "$part" = c ]; then
  # first the batch's rate (a thousand steps of the 12 ships at dx 0.01, reference flume, and one ship):
  # the 12-ship study at dx 0.02 took more than 260 s on 2026-12-21 without a word (--quiet)
  stage tp_batch 120 python3 benchmarks/throughput.py --device "$dev" --only ballast_ship_dx0.01,ballast_batch_12 \
    --no-neighbours --out "$out/res/tp_batch"
  # --health count: the first call (all stops) lost every heeling ship to a single ballast particle
  # found inside a tank wall (3.7 to 4.2 s); counted, each ship runs its 20 s and the table says how often
  stage deep_0.02 260 python3 -m warpsph ballast-sweep --flume deep --dx $D2 $TE --health count \
    --batch 12 --device "$dev" --out "$out/res/deep_0.02"
  if [ "${WITH_FINE:-0}" = 1 ]; then
    stage deep_0.01_case2 110 python3 -m warpsph ballast-sweep --flume deep --dx $D1 --cases 2 --Hs 0.5 $TE \
      --health count --device "$dev" --quiet --out "$out/res/deep_0.01_case2_H0.5"
  fi
elif [ "$part" = d ]; then
  stage drying_0.002 240 python3 benchmarks/drying_walls.py --device "$dev" --dx 0.002 --omega 1,3.75 \
    --periods 3 --out "$out/res/drying_walls_dx0.002.json"
else
  echo "part $part: c or d" >&2; exit 2
fi
# the per-step particle snapshots are not needed here: keep the tables, series and stats
find "$out/res" -name '*.npz' -size +2M -delete 2>/dev/null
pack "results_$part"

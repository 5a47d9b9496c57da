#!/usr/bin/env bash
# The GPU runs of this folder (2026-12-19), one part per device call (each under 600 s):
#   bash gpu_session.sh a OUT   GPU-path checks, throughput before/after "One house" (the old tree in
#                               .old/, git archive of 3ce18d2), the paper's flume and the standing wave
#                               at three resolutions (issue 13), the wave experiments at dx 0.01
#   bash gpu_session.sh b OUT   the sloshing sweep at dx 0.002 (health failures after the reorder fix),
#                               the stress table (benchmarks/stability.py), the wave experiments at 0.005
#   bash gpu_session.sh c OUT   the ship study in the deep flume, 20 s runs, dx 0.02 (12 ships) and 0.01 (6)
# The commands run from the repository root (benchmarks/session.sh); OUT gets results_<part>.tgz.
# SMOKE=1 runs the same commands at tiny sizes on the CPU. OLD: the old tree (default .old).
part=${1:?"part: a or b"}
. "$(dirname "$0")/../../../benchmarks/session.sh" "${2:?OUT folder}"
W="--kernel wendland_c2 --h-factor 2 --alpha 0"
if [ "${SMOKE:-0}" = 1 ]; then
  DXF=0.05; DXS=0.05; DXE=0.05; TE="--t-end 0.5"; SW="--dx 0.01 --omega 8:10:1 --periods 2 --batch 2 --budget-s 60"; Q=--quick
else
  DXF=0.02,0.01,0.005; DXS=0.02,0.01,0.005; DXE=0.01; TE=""; SW="--dx 0.002 --batch 10 --budget-s 260"; Q=""
fi
if [ "$part" = a ]; then
  stage check_gpu 80 python3 benchmarks/check_gpu.py --device "$dev" $Q --out "$out/res/check_gpu.json"
  stage flume_paper 200 python3 benchmarks/waves_decay.py --device "$dev" --case flume-paper --dx $DXF $TE \
    --variants wendland_h2.0_alpha0,base --out "$out/res/flume_paper_gpu.json"
  stage standing 90 python3 benchmarks/waves_decay.py --device "$dev" --dx $DXS --t-end 10 \
    --variants wendland_h2.0_alpha0,base --out "$out/res/standing_gpu.json"
  stage tp_new 45 python3 benchmarks/throughput.py --device "$dev" --only sloshing_tank,ballast_ship --no-neighbours \
    --out "$out/res/tp_new"
  if [ -d "${OLD:-.old}" ]; then
    (cd "${OLD:-.old}" && stage tp_old 45 env PYTHONPATH="$HOME/site:$PWD" python3 benchmarks/throughput.py --device "$dev" \
      --only sloshing_tank,ballast_ship --no-neighbours --out "$out/res/tp_old")
  fi
  stage ciemito_$DXE 40 python3 benchmarks/waves_experiments.py --device "$dev" --experiment ciemito --dx $DXE $W $TE \
    --out "$out/res/ciemito_${DXE}_wendland.json"
  stage hadzic_$DXE 40 python3 benchmarks/waves_experiments.py --device "$dev" --experiment hadzic --dx $DXE $W $TE \
    --out "$out/res/hadzic_${DXE}_wendland.json"
elif [ "$part" = b ]; then
  stage sloshing_sweep 290 python3 benchmarks/sloshing_gpu.py --device "$dev" $SW --skip timing,convergence \
    --out "$out/res/sloshing_sweep"
  stage stability 160 python3 benchmarks/stability.py --device "$dev" ${Q} --out "$out/res/stability_gpu"
  for e in ciemito hadzic; do
    stage ${e}_0.005 50 python3 benchmarks/waves_experiments.py --device "$dev" --experiment $e --dx 0.005 $W \
      --out "$out/res/${e}_0.005_wendland.json"
  done
elif [ "$part" = c ]; then
  # the ship study in the deep flume (issue 14 item 4): 12 ships of 20 s at dx 0.02, batched, then
  # cases 1-3 at H 0.5 and 0.625 at dx 0.01 (the 0.005 runs need a session of their own)
  stage deep_0.02 280 python3 -m warpsph ballast-sweep --flume deep --dx 0.02 --t-end 20 \
    --batch 12 --device "$dev" --quiet --out "$out/res/deep_0.02"
  stage deep_0.01 300 python3 -m warpsph ballast-sweep --flume deep --dx 0.01 --Hs 0.5,0.625 --t-end 20 \
    --batch 6 --device "$dev" --quiet --out "$out/res/deep_0.01"
else
  echo "part $part: a, b or c" >&2; exit 2
fi
pack "results_$part"

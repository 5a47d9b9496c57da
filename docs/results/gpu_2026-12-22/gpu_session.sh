#!/usr/bin/env bash
# The GPU runs of this folder (2026-12-22), one part per device call (each under 600 s):
#   bash gpu_session.sh a OUT   issue 13 at GPU resolutions: the paper's flume at dx 0.01 and 0.005
#                               (the wave scenes' scheme; Wendland C2 at h = 1.5 dx too, the candidate
#                               for the ship's flume), the standing wave at dx 0.02, 0.01, 0.005,
#                               CIEMito and Hadzic at dx 0.01, 0.005 (0.04 to 0.02: the CPU), Madsen's paddle at kh 0.64
#   bash gpu_session.sh b OUT   issue 16 item 6: the stress table at the full profile (STAB_ONLY: its groups, e.g. bodies)
#   bash gpu_session.sh c OUT   issue 14 item 4: the 12 ships of the deep flume at dx 0.02, 20 s, batches of
#                               SHIP_BATCH (4) until SHIP_BUDGET (380 s), progress in the log
#                               (SHIP_SCHEME: physics flags for the ships, default the package's)
#   bash gpu_session.sh d OUT   issue 16: the paper's sloshing sweep at dx 0.002 after the reorder fix,
#                               with the tank's contact floor (SWEEP_PHYSICS: physics flags, e.g. "--wall-contact 0"; SWEEP_OMEGA: e.g. 1:5:0.25, the
#                               frequencies that failed at dx 0.002 on 2026-12-13); the drying walls at
#                               dx 0.002, omega 2, 4, 8 (VARIANTS, e.g. floored,contact=0.01: A1's change)
# The commands run from the repository root (benchmarks/session.sh); OUT gets results_<part>.tgz.
# SMOKE=1 runs the commands at tiny sizes on the CPU.
part=${1:?"part: a, b, c or d"}
. "$(dirname "$0")/../../../benchmarks/session.sh" "${2:?OUT folder}"
W="--kernel wendland_c2 --h-factor 2 --alpha 0"
if [ "${SMOKE:-0}" = 1 ]; then
  DXF1=0.05; DXF2=0.05; DXS=0.05; DXE="0.05"; TEF="--t-end 0.3"; TES="--t-end 0.3"; TEE="--t-end 0.3"
  SO="--dx 0.05 --t-end 0.3"; Q=--quick; ST="--only fixed_dt"
  SHIP="--dx 0.04 --thicken-walls --cases 1 --Hs 0.5 --t-end 0.02 --output-dt 0.01 --batch 1"
  SW="--dx 0.01 --omega 8:10:1 --periods 2 --batch 2 --budget-s 60"; DW="--dx 0.01 --omega 8 --periods 2"
else
  DXF1=0.01; DXF2=0.005; DXS=0.02,0.01,0.005; DXE="${DXE:-0.01 0.005}"; TEF=""; TES="--t-end 10"; TEE=""
  SO="--dx 0.01 --period 1.5"; Q=""; ST="${STAB_ONLY:+--only $STAB_ONLY}"
  SHIP="--dx 0.02 --t-end 20 --batch ${SHIP_BATCH:-4} --time-budget ${SHIP_BUDGET:-380}"
  SW="--dx 0.002 --batch 10 --budget-s 280"; DW="--dx 0.002 --omega 2,4,8 --periods 5"
fi
if [ "$part" = a ]; then
  stage flume_paper_$DXF1 120 python3 benchmarks/waves_decay.py --device "$dev" --case flume-paper --dx $DXF1 $TEF \
    --variants wendland_h2.0_alpha0,wendland_h1.5_alpha0 --out "$out/res/flume_paper_dx$DXF1.json"
  stage flume_paper_$DXF2 150 python3 benchmarks/waves_decay.py --device "$dev" --case flume-paper --dx $DXF2 $TEF \
    --variants wendland_h2.0_alpha0 --out "$out/res/flume_paper_dx$DXF2.json"
  for dx in $DXE; do
    for e in ciemito hadzic; do
      stage ${e}_$dx 60 python3 benchmarks/waves_experiments.py --device "$dev" --experiment $e --dx $dx $W $TEE \
        --out "$out/res/${e}_dx${dx}_wendland_h2_alpha0.json"
    done
  done
  stage second_order 70 python3 benchmarks/waves_second_order.py --device "$dev" $SO $W \
    --out "$out/res/second_order_T1.5_dx0.01_wendland_h2_alpha0.json"
  stage standing 60 python3 benchmarks/waves_decay.py --device "$dev" --dx $DXS $TES \
    --variants wendland_h2.0_alpha0 --out "$out/res/standing.json"
elif [ "$part" = b ]; then
  stage stability ${STAB_LIMIT:-540} python3 benchmarks/stability.py --device "$dev" $Q $ST --out "$out/res/stability_gpu"
elif [ "$part" = c ]; then
  stage deep_0.02 480 python3 -m warpsph ballast-sweep --flume deep $SHIP --health count ${SHIP_SCHEME:-} \
    --device "$dev" --out "$out/res/deep_0.02"
elif [ "$part" = d ]; then
  # the sweep with the tank's defaults (its contact floor, issue 16 item 3); SWEEP_PHYSICS: physics flags
  stage sloshing_sweep 300 python3 benchmarks/sloshing_gpu.py --device "$dev" $SW ${SWEEP_OMEGA:+--omega $SWEEP_OMEGA} --skip timing,convergence \
    ${SWEEP_PHYSICS:-} --out "$out/res/sloshing_sweep"
  if [ -n "${VARIANTS:-}" ]; then
    stage drying_walls 250 python3 benchmarks/drying_walls.py --device "$dev" $DW --variants "$VARIANTS" \
      --out "$out/res/drying_walls_dx0.002.json"
  fi
else
  echo "part $part: a, b, c or d" >&2; exit 2
fi
# the per-step particle snapshots are not needed here: keep the tables, series and stats
find "$out/res" -name '*.npz' -size +2M -delete 2>/dev/null
pack "results_$part"

#!/usr/bin/env bash
# Every GPU measurement of the docs, in two parts that each fit one device call (10 minutes).
#   bash benchmarks/gpu_session.sh a OUT     throughput, dam-break and hydrostatic convergence,
#                                            sloshing timing and convergence
#   bash benchmarks/gpu_session.sh b OUT     the paper's sloshing sweep, the ballast study
# Second session (wall pressure floored at 0 in the sloshing and ship scenes, rigid-body contact):
#   bash benchmarks/gpu_session.sh c OUT     sloshing timing (omega 4, dx 0.002) and the full sweep
#                                            1:10:0.25 at dx 0.002, batched 10 frequencies a launch
#   bash benchmarks/gpu_session.sh d OUT     the flap's waves on the flume (dx 0.01), the heeled
#                                            calm-water check, the ship study at H = 0.25, 0.375
#   bash benchmarks/gpu_session.sh e OUT     the ship study at H = 0.5, 0.625; the batched sloshing
#                                            groups omega 1 to 5 again, with each member's own health
# (the sloshing convergence, dx 0.004/0.003/0.002 x omega 2/4/8 one run at a time, ran as
#  python3 benchmarks/sloshing_gpu.py --device cuda:0 --conv-dx 0.004,0.003,0.002 --conv-omega 2,4,8
#  --budget-s 230 --skip timing,sweep --out OUT)
# SMOKE=1 runs the same commands at tiny sizes on the CPU (to check them before a GPU call).
set -u
part=$1
out=$2
dev=${DEVICE:-cuda:0}
mkdir -p "$out/res"
log() { echo "== $(date +%T) $*"; }
run() {  # run NAME TIMEOUT COMMAND...: keep going when one fails, log each to its own file
  local name=$1 limit=$2; shift 2
  log "$name"
  timeout "$limit" "$@" > "$out/res/$name.log" 2>&1
  echo "   rc=$? $(tail -c 1500 "$out/res/$name.log" | grep -v '^Module' | tail -n 25)"
}
if [ "${SMOKE:-0}" = 1 ]; then
  dev=cpu
  TP="--only sloshing_tank,dambreak_2d_10k --steps 4 --no-neighbours"
  CD="--resolutions 10"; CH="--resolutions 10 --t-end 0.1"
  SL="--dx 0.01 --conv-dx 0.01 --conv-omega 8 --omega 8:10:2 --periods 2 --budget-s 60"
  BA="--dx 0.04 --t-end 0.2 --Hs 0.5 --cases 2 --flume-t-end 0 --time-budget 30"
  SW="--dx 0.01 --omega 8:10:1 --periods 2 --batch 2 --budget-s 60"; TM="--dx 0.01 --periods 2"
  SR="--dx 0.01 --omega 1:3:1 --periods 2 --batch 2 --budget-s 60"
  FL="--dx 0.04 --flume-t-end 0.3"; HC="--dx 0.04 --heels 0,2 --heel-t-end 0.3"; HK="--dx 0.04 --heel-t-end 0.3"
  B1="--dx 0.04 --t-end 0.2 --Hs 0.25 --flume-t-end 0 --time-budget 60"
  B2="--dx 0.04 --t-end 0.2 --Hs 0.625 --flume-t-end 0 --time-budget 60"
else
  TP=""; CD="--resolutions 50,100,200,400"; CH="--resolutions 20,40,80,160 --t-end 2.0"
  SL="--dx 0.002 --budget-s 170 --workers 4"
  BA="--dx 0.01 --t-end 10 --time-budget 140"
  SW="--dx 0.002 --batch 10 --budget-s 330"; TM="--dx 0.002"
  SR="--dx 0.002 --omega 1:5:0.25 --batch 10 --budget-s 200"
  FL="--dx 0.01 --flume-t-end 8"; HC="--dx 0.01 --heels 0,1,2,3,5 --heel-t-end 4"; HK="--dx 0.01 --heel-t-end 4"
  B1="--dx 0.01 --t-end 10 --Hs 0.25,0.375 --flume-t-end 0 --time-budget 290"
  B2="--dx 0.01 --t-end 10 --Hs 0.5,0.625 --flume-t-end 0 --time-budget 290"
fi
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null
if [ "$part" = a ]; then
  run check_tiled 60 python3 benchmarks/check_tiled.py --device "$dev"
  grep -q "tiled passes agree" "$out/res/check_tiled.log" || { export WARPSPH_TILED=0; echo "   tiled passes OFF"; }
  run throughput 180 python3 benchmarks/throughput.py --device "$dev" --out "$out/res/throughput" $TP
  run convergence_dambreak 120 python3 benchmarks/convergence.py --case dambreak --device "$dev" $CD --out "$out/res/convergence_dambreak"
  run convergence_hydrostatic 60 python3 benchmarks/convergence.py --case hydrostatic --device "$dev" $CH --out "$out/res/convergence_hydrostatic"
  run sloshing_timing_convergence 90 python3 benchmarks/sloshing_gpu.py --device "$dev" $SL --skip sweep --out "$out/res/sloshing_tc"
elif [ "$part" = c ]; then
  run check_tiled 60 python3 benchmarks/check_tiled.py --device "$dev"
  grep -q "tiled passes agree" "$out/res/check_tiled.log" || { export WARPSPH_TILED=0; echo "   tiled passes OFF"; }
  run sloshing_timing 60 python3 benchmarks/sloshing_gpu.py --device "$dev" $TM --skip sweep,convergence --out "$out/res/sloshing_timing"
  run sloshing_sweep 420 python3 benchmarks/sloshing_gpu.py --device "$dev" $SW --skip timing,convergence --out "$out/res/sloshing_sweep"
elif [ "$part" = d ]; then
  run flume 70 python3 benchmarks/ballast_gpu.py --device "$dev" --flume-only $FL --out "$out/res/flume"
  run heel_check 120 python3 benchmarks/ballast_gpu.py --device "$dev" --heel-check $HC --out "$out/res/heel"
  run heel_control 45 python3 benchmarks/ballast_gpu.py --device "$dev" --heel-check --heel-H 0.25 --heels 3 $HK --out "$out/res/heel_control"
  run ballast_low 340 python3 benchmarks/ballast_gpu.py --device "$dev" --jobs 1 $B1 --out "$out/res/ballast_low"
elif [ "$part" = e ]; then
  run ballast_high 340 python3 benchmarks/ballast_gpu.py --device "$dev" --jobs 1 $B2 --out "$out/res/ballast_high"
  run sloshing_resonance 240 python3 benchmarks/sloshing_gpu.py --device "$dev" $SR --skip timing,convergence --out "$out/res/sloshing_resonance"
else
  run sloshing_sweep 200 python3 benchmarks/sloshing_gpu.py --device "$dev" $SL --skip timing,convergence --out "$out/res/sloshing_sweep"
  run ballast 250 python3 benchmarks/ballast_gpu.py --device "$dev" $BA --out "$out/res/ballast"
fi
tar czf "$out/results_$part.tgz" -C "$out/res" . && rm -rf "$out/res"
ls -la "$out"

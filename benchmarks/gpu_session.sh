#!/usr/bin/env bash
# Every GPU measurement of the docs, in two parts that each fit one device call (10 minutes).
#   bash benchmarks/gpu_session.sh a OUT     throughput, dam-break and hydrostatic convergence,
#                                            sloshing timing and convergence
#   bash benchmarks/gpu_session.sh b OUT     the paper's sloshing sweep, the ballast study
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
else
  TP=""; CD="--resolutions 50,100,200,400"; CH="--resolutions 20,40,80,160 --t-end 2.0"
  SL="--dx 0.002 --budget-s 170 --workers 4"
  BA="--dx 0.01 --t-end 10 --time-budget 140"
fi
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null
if [ "$part" = a ]; then
  run check_tiled 60 python3 benchmarks/check_tiled.py --device "$dev"
  grep -q "tiled passes agree" "$out/res/check_tiled.log" || { export WARPSPH_TILED=0; echo "   tiled passes OFF"; }
  run throughput 180 python3 benchmarks/throughput.py --device "$dev" --out "$out/res/throughput" $TP
  run convergence_dambreak 120 python3 benchmarks/convergence.py --case dambreak --device "$dev" $CD --out "$out/res/convergence_dambreak"
  run convergence_hydrostatic 60 python3 benchmarks/convergence.py --case hydrostatic --device "$dev" $CH --out "$out/res/convergence_hydrostatic"
  run sloshing_timing_convergence 90 python3 benchmarks/sloshing_gpu.py --device "$dev" $SL --skip sweep --out "$out/res/sloshing_tc"
else
  run sloshing_sweep 200 python3 benchmarks/sloshing_gpu.py --device "$dev" $SL --skip timing,convergence --out "$out/res/sloshing_sweep"
  run ballast 250 python3 benchmarks/ballast_gpu.py --device "$dev" $BA --out "$out/res/ballast"
fi
tar czf "$out/results_$part.tgz" -C "$out/res" . && rm -rf "$out/res"
ls -la "$out"

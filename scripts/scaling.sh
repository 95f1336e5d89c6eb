#!/usr/bin/env bash
# Scaling figures of docs/PERFORMANCE.md: wall time of the 200-case sweep
# studies/scaling_200.ini against local workers (1, 2) and MPI ranks (1, 2, 4
# on loopback; rank 0 dispatches), and the cost of one reference-engine drc
# vehicle-bridge run against axles and modes. Run on an idle machine after a
# build (scripts/setup.sh or scripts/test.sh):
#   bash scripts/scaling.sh [OUT_DIR]       (default runs/scaling)
set -euo pipefail
cd "$(dirname "$0")/.."
vrths=build/apps/vrths
out=${1:-runs/scaling}
[ -x "$vrths" ] || { echo "scaling.sh: $vrths not built (run scripts/test.sh first)" >&2; exit 1; }
mkdir -p "$out"
mpi_flags=(--oversubscribe --bind-to none)
[ "$(id -u)" = 0 ] && mpi_flags+=(--allow-run-as-root)
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_btl=self,tcp

seconds() {  # wall seconds of a command, its output kept in $out/log
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >>"$out/log" 2>&1
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'
}

echo "200-case sweep (studies/scaling_200.ini: 2 s reference drc chirps)"
echo "| runner | wall [s] |"
echo "|---|---|"
for w in 1 2; do
    rm -rf "$out/w$w"
    echo "| $w local worker(s) | $(seconds "$vrths" sweep --study studies/scaling_200.ini --workers "$w" --out "$out/w$w") |"
done
if command -v mpirun >/dev/null; then
    for n in 1 2 4; do
        rm -rf "$out/mpi$n"
        echo "| MPI, $n rank(s) | $(seconds mpirun "${mpi_flags[@]}" -np "$n" "$vrths" sweep --study studies/scaling_200.ini --out "$out/mpi$n") |"
    done
fi

echo
echo "one vbi drc run, reference engine: engine wall time per control sample [us]"
echo "| train | axles | 10 modes/span | 40 modes/span | 160 modes/span |"
echo "|---|---|---|---|---|"
for train in off constant ${VRTHS_SCALING_TRAINS:-}; do
    axles=1
    [ "$train" != off ] && axles=32
    row="| $train | $axles |"
    for m in 10 40 160; do
        d="$out/vbi-$train-$m"
        "$vrths" vbi --engine reference --controller drc --train "$train" --bridge.modes "$m" --out "$d" >>"$out/log" 2>&1
        us=$(awk -F'[:,]' '/"samples"/ { n = $2 } /"wall_time_s"/ { w = $2 } END { printf "%.1f", 1e6 * w / n }' "$d/metrics.json")
        row="$row $us |"
    done
    echo "$row"
done

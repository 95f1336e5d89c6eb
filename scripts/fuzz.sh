#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz and fuzzes each for a fixed time.
#
#   scripts/fuzz.sh [--time SECONDS] [--jobs N] [HARNESS...]
#
#   --time SECONDS  how long each harness runs (default 600)
#   --jobs N        harnesses fuzzed at once (default 1; each uses one core)
#   HARNESS         ini json study run_recording recording track_profile plugin
#                   link openfresco link_session
#                   (default: all)
#
# Build tree build-fuzz (VRTHS_FUZZ_BUILD_DIR), clang with
# -fsanitize=fuzzer,address,undefined (installs clang through
# scripts/install-deps.sh --fuzz if missing). Each harness starts from its
# kept corpus tests/fuzz/corpus/NAME and its regressions, runs at nice 10
# with -rss_limit_mb=2048, -timeout=25 and the harness's -max_len; the log is
# build-fuzz/fuzz-logs/NAME.log, new inputs go to build-fuzz/fuzz-corpus/NAME,
# and what adds coverage is merged (-merge=1) into the kept corpus at the end.
# Prints a line per harness (seconds, executions, corpus files, crashes) and
# exits 1 naming the crash files if any harness found a crash, leak, timeout
# or out-of-memory input (libFuzzer writes it to build-fuzz/fuzz-crashes/NAME/).
set -euo pipefail
cd "$(dirname "$0")/.."
all=(ini json study run_recording recording track_profile plugin link openfresco link_session)
time_s=600
jobs=1
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) time_s=${2:?--time needs SECONDS}; shift 2 ;;
    --jobs) jobs=${2:?--jobs needs N}; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [[ " ${all[*]} " == *" $1 "* ]] || { echo "fuzz.sh: unknown harness '$1' (known: ${all[*]})" >&2; exit 2; }
       names+=("$1"); shift ;;
  esac
done
[[ "$time_s" =~ ^[0-9]+$ && "$time_s" -ge 1 ]] || { echo "fuzz.sh: --time must be a whole number >= 1" >&2; exit 2; }
[[ "$jobs" =~ ^[0-9]+$ && "$jobs" -ge 1 ]] || { echo "fuzz.sh: --jobs must be a whole number >= 1" >&2; exit 2; }
[ ${#names[@]} -gt 0 ] || names=("${all[@]}")

command -v clang++ >/dev/null && dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "ok installed" ||
  bash scripts/install-deps.sh --fuzz
build=${VRTHS_FUZZ_BUILD_DIR:-build-fuzz}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVRTHS_FUZZ=ON -DBUILD_TESTING=OFF \
  "${launcher[@]}" ${VRTHS_SIMBODY_DIR+-DVRTHS_SIMBODY_DIR="$VRTHS_SIMBODY_DIR"} >/dev/null
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done
nice -n 10 cmake --build "$build" -j"$jobs" --target "${targets[@]}"

# Longest input per harness: the readers' own bounds are what is tested, the
# recording needs its 500 rows.
max_len() {
  case "$1" in
    recording) echo 65536 ;;
    run_recording|json|track_profile) echo 16384 ;;
    link) echo 9000 ;;  # past the largest message (8192 bytes)
    link_session) echo 16384 ;;  # a sequence of datagrams, one past the largest
    openfresco) echo 64 ;;  # the 44-byte header and a little more
    *) echo 4096 ;;
  esac
}
logs=$build/fuzz-logs
mkdir -p "$logs"
run_one() {
  local n=$1 kept=tests/fuzz/corpus/$1 work=$build/fuzz-corpus/$1 crashes=$build/fuzz-crashes/$1/
  mkdir -p "$work" "$crashes"
  local dirs=("$work" "$kept")
  [ -d "tests/fuzz/regressions/$n" ] && dirs+=("tests/fuzz/regressions/$n")
  local start=$(date +%s)
  set +e
  nice -n 10 "$build/tests/fuzz/fuzz_$n" -max_total_time="$time_s" -rss_limit_mb=2048 -timeout=25 \
    -max_len="$(max_len "$n")" -print_final_stats=1 -artifact_prefix="$crashes" "${dirs[@]}" >"$logs/$n.log" 2>&1
  local rc=$?
  set -e
  echo "seconds=$(( $(date +%s) - start )) rc=$rc" >>"$logs/$n.log"
}
running=0
for n in "${names[@]}"; do
  run_one "$n" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

status=0
printf '%-14s %8s %12s %8s %8s\n' harness seconds execs corpus crashes
for n in "${names[@]}"; do
  log=$logs/$n.log crashes=$build/fuzz-crashes/$n
  # What adds coverage to the kept corpus (its files stay, minimized ones are added).
  nice -n 10 "$build/tests/fuzz/fuzz_$n" -merge=1 -rss_limit_mb=2048 -timeout=25 -max_len="$(max_len "$n")" \
    "tests/fuzz/corpus/$n" "$build/fuzz-corpus/$n" >>"$logs/$n.merge.log" 2>&1 || true
  execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -1)
  secs=$(sed -n 's/^seconds=\([0-9]*\).*/\1/p' "$log" | tail -1)
  found=$(find "$crashes" -type f | wc -l)
  printf '%-14s %8s %12s %8s %8s\n' "$n" "${secs:-?}" "${execs:-?}" "$(ls "tests/fuzz/corpus/$n" | wc -l)" "$found"
  if [ "$found" -gt 0 ] || ! grep -q "^seconds=.* rc=0" "$log"; then
    status=1
    find "$crashes" -type f | sed 's/^/fuzz.sh: crash file: /' >&2
    echo "fuzz.sh: $n did not run clean: see $log" >&2
  fi
done
exit $status

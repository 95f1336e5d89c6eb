#!/usr/bin/env bash
# Builds vrths with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DVRTHS_SANITIZE=address,undefined, in build-sanitize) and runs the
# test suite under them: every CTest test (unit, integration, cli, the install
# test, the fuzz replays, octave and the configure checks) but the few whose
# code shorter tests run here too (skipped, below), and the Python module's
# pytest suite but two of its tests, in two processes (below). The test
# programs' own code is built at -O1 here (tests/CMakeLists.txt: a fifth to
# two fifths less compile time), vrths at -O2. A sanitizer report (a memory
# error, a leak, undefined behaviour) aborts the process that made it, so the
# test fails. CI (.ci/run) runs it after the plain suite. Options by
# environment, as scripts/test.sh:
#   VRTHS_SANITIZE_BUILD_DIR  build directory (default build-sanitize)
#   VRTHS_SIMBODY_DIR  as for scripts/test.sh
# Warnings are not errors here (the plain build, scripts/test.sh with
# VRTHS_WERROR=ON, is their gate): under ASan GCC 12 reports false
# maybe-uninitialized warnings, e.g. in libstdc++'s <regex>.
# Usage: scripts/sanitize.sh [CTEST_ARGS...]   (e.g. -R Sweep to run a subset; then pytest is skipped)
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
bash scripts/install-deps.sh
build=${VRTHS_SANITIZE_BUILD_DIR:-build-sanitize}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVRTHS_SANITIZE=address,undefined -DVRTHS_WERROR=OFF \
  ${VRTHS_SIMBODY_DIR+-DVRTHS_SIMBODY_DIR="$VRTHS_SIMBODY_DIR"}
cmake --build "$build" -j"$(nproc)"

# Every process the tests start (vrths, MPI ranks, the install test's
# programs) inherits these. Leaks are reported except those of the
# uninstrumented libraries listed in tests/sanitize/lsan.supp.
# handle_segv/handle_abort=0: a deliberate crash (the crash test plug-in)
# dies by its signal as in a plain build; memory errors are still found by
# the instrumentation, and an ASan report still aborts.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:handle_segv=0:handle_sigbus=0:handle_abort=0"
# The MPI tests' ranks are not leak-checked (tests/SweepSupport.h: Open
# MPI's runtime keeps, and partly unloads, its allocations at exit).
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0"
# The whole suite but these tests, whose code shorter tests also run here
# (the plain suite runs them all; under ASan each takes 14-20x its
# plain time):
skipped=(
  # long physics comparisons: the train's exact coupling, the clean track
  # start on both engines, the tight-tolerance run (~20 min together)
  'TrainVehicles[.](StaggeredCouplingMatchesTheExactCoupling|RthsWithVehiclesAgainstTheStandardModel|StandardModelWithVehiclesAgreesOnBothEngines)'
  'TrackCleanStart[.].*'
  'Engines[.]DefaultAccuracyIsWithin1e4OfATightRun'
  # a million-case study expanded before its disk check refuses it (80 s under
  # ASan, 6 s plain, near the test's own 120 s kill); the expansion and the
  # refusal of smaller studies run in the other Sweep tests
  'Sweep[.]ASweepLargerThanItsDiskIsRefusedBeforeAnythingIsWritten'
  # ~80 tunings of a 2 s chirp (42 s under ASan); the same constrained tuning,
  # its margin bound and the front run here in pytest's
  # test_constrained_tune_and_pareto_equal_cli, in process and in the binary
  'ConstrainedTuning[.]TheBestMeetsItsConstraintOnTheBoundAndSaysSo'
)
skip="^($(IFS='|'; echo "${skipped[*]}"))\$"
if [ $# -eq 0 ]; then set -- -E "$skip"; full=1; else full=0; fi
(cd "$build" && ctest --output-on-failure -j"$(nproc)" -LE python "$@")
[ $full -eq 1 ] || exit 0

# The Python interpreter is not instrumented: the sanitizer runtimes are
# preloaded for it, and leak checking is off (CPython does not free
# everything at exit).
python=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
runtimes="$(g++ -print-file-name=libasan.so):$(g++ -print-file-name=libubsan.so)"
# VRTHS_SANITIZED=1: pytest skips its slowest test (the car study's 60 cases).
# -k leaves out the million-case sweep's refusal (a quarter of this pytest's
# time under ASan): the C++ of it is the CTest test skipped above, and the
# module's sweep (study files, refusals as ValueError) runs in the other
# sweep tests here.
pytest_sanitized() {
  LD_PRELOAD="$runtimes" ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" VRTHS_SANITIZED=1 \
    PYTHONPATH="$PWD/$build/python${PYTHONPATH:+:$PYTHONPATH}" VRTHS_BUILD="$PWD/$build" \
    VRTHS_PLUGIN=$(ls "$build"/controllers/plugins/extrapolation/*.so 2>/dev/null | head -1) \
    "${python:-python3}" -m pytest -q -p no:cacheprovider "$@" tests/python
}
# pytest runs one test at a time: on two cores or more, two pytest processes,
# the tests named for tune (the tunings: about half of this pytest's time) beside
# the rest, each in its own temporary directory; together they run every test
# once. Their reports are shown one after the other; either failing fails this.
if [ "$(nproc)" -lt 2 ]; then
  pytest_sanitized -k 'not larger_than_its_disk'
  exit
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/vrths_sanitize_pytest.XXXXXX")
trap 'rm -rf "$work"' EXIT
pytest_sanitized --basetemp="$work/a" -k 'tune and not larger_than_its_disk' >"$work/a.log" 2>&1 &
first=$!
status=0
pytest_sanitized --basetemp="$work/b" -k 'not tune and not larger_than_its_disk' >"$work/b.log" 2>&1 || status=1
wait $first || status=1
cat "$work/a.log" "$work/b.log"
exit $status

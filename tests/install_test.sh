#!/usr/bin/env bash
# Installs a vrths build into a temporary prefix, checks the man page, the
# bash completion, the MATLAB/Octave toolbox and the Python module are
# there (and the completion and the module work), then, against that prefix
# only (CMAKE_PREFIX_PATH, no source tree on the include path):
#   - builds the example plug-in out of the tree and runs it with the
#     installed binary (`vrths controllers`, a short `vrths chirp`);
#   - builds the run-API example program (docs/examples/run_api) and runs it,
#     which also shows that a statically linked program finds the built-in
#     controllers (drc).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [CXX_COMPILER]
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
cxx=${3:-c++}

work=$(mktemp -d "${TMPDIR:-/tmp}/vrths_install_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "install failed"; }
vrths=$prefix/bin/vrths
[ -x "$vrths" ] || fail "no $vrths"
for h in controllers/plugin/vrths_plugin.h controllers/plugin/vrths_plugin.hpp controllers/Controller.h controllers/Plugin.h models/Config.h models/Parameters.h models/Signals.h \
         apps/runs/Run.h; do
  [ -f "$prefix/include/vrths/$h" ] || fail "header $h not installed"
done
# What a user finds besides the binary: the man page and the bash completion
# (generated from the command table), the MATLAB/Octave toolbox, the Python
# module (when built) in Debian's directory of packaged modules.
man=$prefix/share/man/man1/vrths.1
[ -s "$man" ] || fail "no man page $man"
grep -q '^\.TH VRTHS 1' "$man" || fail "$man is not a man page"
completion=$prefix/share/bash-completion/completions/vrths
[ -s "$completion" ] || fail "no bash completion $completion"
words=$(bash -c "source '$completion'; COMP_WORDS=(vrths chirp --controller dr); COMP_CWORD=3; _vrths; echo \${COMPREPLY[*]}")
[ "$words" = "drc drc-preview" ] || fail "the installed completion offers '$words' for vrths chirp --controller dr"
for m in vrths_run.m vrths_load.m vrths_plot_example.m; do
  [ -f "$prefix/share/vrths/matlab/$m" ] || fail "toolbox file $m not installed"
done
if ls "$build"/python/vrths.*.so >/dev/null 2>&1; then
  module=$(ls "$prefix"/lib/python3/dist-packages/vrths.*.so 2>/dev/null | head -n1)
  [ -n "$module" ] || fail "the Python module is not installed in lib/python3/dist-packages"
  # A sanitizer build's module needs the runtimes preloaded into the
  # uninstrumented CPython (as scripts/sanitize.sh does for pytest).
  # (ldd's output taken whole: `ldd | grep -q` under pipefail fails when
  # grep's early exit breaks ldd's pipe, a race that left the preload out.)
  preload=""
  if [[ $(ldd "$module") == *libasan* ]]; then
    preload="$("$cxx" -print-file-name=libasan.so):$("$cxx" -print-file-name=libubsan.so)"
  fi
  LD_PRELOAD="$preload" ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
    PYTHONPATH=$prefix/lib/python3/dist-packages python3 -c "import vrths, sys; assert vrths.__file__.startswith(sys.argv[1])" \
    "$prefix" || fail "the installed Python module does not import"
fi
config=$(find "$prefix" -name vrthsConfig.cmake | head -n1)
[ -n "$config" ] || fail "no vrthsConfig.cmake installed"

# The user's side: their own compiler flags, the build type that defines
# NDEBUG (the vrths targets must undo it), nothing from the source tree.
configure() {  # SOURCE BINARY
  cmake -S "$1" -B "$2" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CXX_COMPILER="$cxx" >"$2.log" 2>&1 || { cat "$2.log"; fail "configuring $1 failed"; }
  cmake --build "$2" -j2 >>"$2.log" 2>&1 || { cat "$2.log"; fail "building $1 failed"; }
}

configure "$src/controllers/plugins/extrapolation" "$work/plugin"
plugin=$work/plugin/libvrths_extrapolation.so
[ -f "$plugin" ] || fail "the plug-in build made no $plugin"
# The C ABI: the plug-in exports its entry point and nothing else of its own.
exported=$(nm -D --defined-only "$plugin" | awk '$2 ~ /^[TDBVW]$/ {print $3}' | grep -v '^_' || true)
[ "$exported" = "vrths_plugin_entry" ] || fail "the plug-in exports '$exported', not only vrths_plugin_entry"
"$vrths" controllers --plugin "$plugin" >"$work/controllers.txt" || fail "vrths controllers --plugin exited $?"
grep -q '^ *extrap' "$work/controllers.txt" || { cat "$work/controllers.txt"; fail "extrap is not listed"; }
"$vrths" chirp --plugin "$plugin" --controller extrap --chirp.duration 0.5 --engine reference \
         --out "$work/run" >"$work/chirp.txt" 2>&1 || { cat "$work/chirp.txt"; fail "vrths chirp with the plug-in failed"; }
[ -f "$work/run/metrics.json" ] || fail "the plug-in's chirp wrote no metrics.json"

configure "$src/docs/examples/run_api" "$work/run_api"
"$work/run_api/vrths_run_api" chirp.duration 0.5 >"$work/run_api.txt" 2>&1 || {
  cat "$work/run_api.txt"; fail "the run-API example failed"; }
grep -Eq '^J2 = [0-9.]+ %' "$work/run_api.txt" || { cat "$work/run_api.txt"; fail "the run-API example printed no J2"; }
cat "$work/run_api.txt"
echo "install_test: ok"

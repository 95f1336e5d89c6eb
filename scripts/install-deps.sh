#!/usr/bin/env bash
# Installs the Debian packages vrths needs to build and test (run as root).
#
#   scripts/install-deps.sh                  Debian's packages (Simbody: Debian's binary)
#   scripts/install-deps.sh --fast-simbody   also a Release build of Debian's own Simbody
#                                            source package, once, into VRTHS_SIMBODY_PREFIX
#                                            (default /opt/vrths/simbody); docs/PERFORMANCE.md
#   scripts/install-deps.sh --fuzz           also clang and libFuzzer for scripts/fuzz.sh
#   scripts/install-deps.sh --deb            also debootstrap for scripts/check-deb.sh
set -euo pipefail
fast=0
fuzz=0
deb=0
for arg in "$@"; do
  case "$arg" in
    --fast-simbody) fast=1 ;;
    --fuzz) fuzz=1 ;;
    --deb) deb=1 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (known: --fast-simbody, --fuzz, --deb)" >&2; exit 2 ;;
  esac
done
PKGS=(build-essential cmake clang-format libsimbody-dev libeigen3-dev libosmesa6-dev
      libboost-program-options-dev libpng-dev libgtest-dev libopenmpi-dev openmpi-bin
      pkg-config libplplot-dev plplot-driver-cairo nlohmann-json3-dev libnlopt-dev libnlopt-cxx-dev
      python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
      libmatio-dev octave jupyter-nbconvert python3-ipykernel dpkg-dev file
      man-db bash-completion)
# libmatio-dev: the MAT-files of output.mat; octave (its octave-cli): the
# test of the MATLAB/Octave toolbox in apps/matlab (CTest octave.Toolbox).
# jupyter-nbconvert, python3-ipykernel: pytest executes the notebook
# docs/examples/lab_loop.ipynb (tests/python/test_notebook.py).
# dpkg-dev (dpkg-shlibdeps) and file: `cpack -G DEB` declaring the
# libraries the binary and the Python module link as the .deb's Depends.
# man-db and bash-completion: `man vrths` and the completion that
# scripts/setup.sh installs work on a minimal Debian too.
# What the fast Simbody needs besides: dpkg-source (apt-get source) and
# Simbody's own build dependencies without the visualizer.
[ "$fast" -eq 0 ] || PKGS+=(dpkg-dev liblapack-dev libblas-dev)
# The fuzz build (scripts/fuzz.sh, tests/fuzz): clang, whose libclang-rt-14-dev
# holds libFuzzer's runtime (libclang_rt.fuzzer) and the sanitizers';
# libfuzzer-14-dev is libFuzzer as a library of its own, for builds that link
# it by name. Only on request: the normal build and CI's tests need neither.
[ "$fuzz" -eq 0 ] || PKGS+=(clang libclang-rt-14-dev libfuzzer-14-dev)
# scripts/check-deb.sh: a fresh Debian root to install the .deb in (only on
# request: neither the build nor CI's tests need it).
[ "$deb" -eq 0 ] || PKGS+=(debootstrap)
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
else
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "$fast" -eq 1 ] || exit 0

# --- The fast Simbody -------------------------------------------------------
# Debian's libsimbody 3.7 is compiled without NDEBUG (every realization runs
# Simbody's internal checks). Its own source package, fetched through apt and
# built Release (NDEBUG), is the same code ~2x faster for vrths. The marker
# file says what was built; CMake reads it and builds vrths with NDEBUG
# against this prefix (CMakeLists.txt, docs/TESTING.md).
prefix=${VRTHS_SIMBODY_PREFIX:-/opt/vrths/simbody}
marker=$prefix/vrths-simbody-build.txt
if [ -f "$marker" ]; then
  echo "install-deps: fast Simbody present in $prefix ($(grep '^version=' "$marker" | cut -d= -f2), Release, NDEBUG): nothing to do"
  exit 0
fi
version=$(dpkg-query -W -f='${source:Version}' libsimbody-dev)
work=${VRTHS_SIMBODY_WORK:-/var/tmp/vrths-simbody-src}
echo "install-deps: building Simbody $version (Debian's source package) Release into $prefix (about 10 minutes on 2 cores)"
$SUDO rm -rf "$work"
$SUDO mkdir -p "$work/apt/lists/partial" "$work/apt/cache/archives/partial" "$work/apt/parts" "$work/src"
# A private apt source list: a deb-src line for each Debian archive entry the
# machine already uses (one-line .list and deb822 .sources), private lists
# and cache; the system's apt configuration is not touched.
{
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    sed -n -E 's/^[[:space:]]*deb[[:space:]]+/deb-src /p' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    # deb822 stanzas: keep those of Types deb, as one-line deb-src entries.
    awk 'function flush() { if (types ~ /(^| )deb( |$)/ && uris != "") {
             n = split(suites, s, " "); for (i = 1; i <= n; i++)
               printf "deb-src %s%s %s %s\n", (key != "" ? "[signed-by=" key "] " : ""), uris, s[i], comps }
           types = uris = suites = comps = key = "" }
         /^[[:space:]]*$/ { flush(); next }
         /^Types:/ { sub(/^Types:[[:space:]]*/, ""); types = $0 }
         /^URIs:/ { sub(/^URIs:[[:space:]]*/, ""); uris = $0 }
         /^Suites:/ { sub(/^Suites:[[:space:]]*/, ""); suites = $0 }
         /^Components:/ { sub(/^Components:[[:space:]]*/, ""); comps = $0 }
         /^Signed-By:/ { sub(/^Signed-By:[[:space:]]*/, ""); key = $0 }
         END { flush() }' "$f"
  done
} | grep -E '[[:space:]]https?://[^[:space:]]*/debian(-security)?/?[[:space:]]' | $SUDO tee "$work/apt/sources.list" >/dev/null
if [ ! -s "$work/apt/sources.list" ]; then
  echo "install-deps: no Debian archive entry in /etc/apt/sources.list{,.d}: cannot fetch Simbody's source" >&2
  exit 1
fi
APT_OPTS=(-o "Dir::Etc::SourceList=$work/apt/sources.list" -o "Dir::Etc::SourceParts=$work/apt/parts"
          -o "Dir::State::Lists=$work/apt/lists" -o "Dir::Cache=$work/apt/cache")
$SUDO apt-get "${APT_OPTS[@]}" update -qq
(cd "$work/src" && $SUDO apt-get "${APT_OPTS[@]}" source -qq "simbody=$version")
srcdir=$(find "$work/src" -mindepth 1 -maxdepth 1 -type d -name 'simbody-*' | head -n 1)
[ -n "$srcdir" ] || { echo "install-deps: apt-get source simbody gave no source tree" >&2; exit 1; }
# Release (with NDEBUG), no tests, examples or visualizer: only the libraries
# (Debian's patches want SIMBODY_VISUALIZER_INSTALL_DIR set all the same).
# nice: the machine's cores are shared.
$SUDO cmake -S "$srcdir" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF -DBUILD_VISUALIZER=OFF -DINSTALL_DOCS=OFF \
  -DSIMBODY_VISUALIZER_INSTALL_DIR="$prefix/libexec/simbody" >/dev/null
start=$(date +%s)
$SUDO nice -n 10 cmake --build "$work/build" -j"$(nproc)"
$SUDO cmake --install "$work/build" >/dev/null
minutes=$(( ($(date +%s) - start + 30) / 60 ))
printf '%s\n' "# Simbody built by vrths's scripts/install-deps.sh --fast-simbody; cmake/VrthsSimbody.cmake reads it." \
  "version=${version%%+*}" "debian_source=simbody $version" "build_type=Release" "ndebug=ON" \
  "built=$(date -u +%Y-%m-%dT%H:%M:%SZ) in ${minutes} min" | $SUDO tee "$marker" >/dev/null
$SUDO rm -rf "$work"
echo "install-deps: fast Simbody installed in $prefix (built in ${minutes} min); configure vrths anew (it finds it)"

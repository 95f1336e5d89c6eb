#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages vrths needs,
# builds it optimized (NDEBUG as the Simbody found, cmake/VrthsSimbody.cmake),
# installs the whole project (`cmake --install build`, prefix VRTHS_PREFIX,
# default /usr/local: bin/vrths on PATH, the man page, the bash completion,
# the Python module, the MATLAB/Octave toolbox, the example plug-in, the
# libraries, headers and CMake package) and runs the default study with the
# embedded defaults (the paper's values). The Python module also goes into
# the system Python's site directory, so `python3 -c "import vrths"` works
# anywhere afterwards (docs/PYTHON.md). build/install_manifest.txt and
# build/install_manifest_python.txt list every file installed: `xargs rm -f
# < FILE` for each removes them (docs/TESTING.md, "Installing").
#   scripts/setup.sh                  Debian's Simbody binary (a few minutes)
#   scripts/setup.sh --fast-simbody   first builds Debian's Simbody source Release
#                                     (install-deps.sh --fast-simbody, ~10-30 min
#                                     once); vrths then runs ~2x faster on it
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${VRTHS_PREFIX:-/usr/local}
bash scripts/install-deps.sh "$@"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO cmake --install build --prefix "$prefix"
if [ -n "$(ls build/python/vrths.*.so 2>/dev/null)" ]; then
  # PREFIX/lib/python3/dist-packages (above) is Debian's directory of
  # packaged modules, which python3 searches only for /usr: the component
  # puts the module where Debian's python3 finds it for any prefix.
  $SUDO cmake --install build --component python
  # A python3 first on PATH that is not Debian's (pyenv, a venv) does not
  # see Debian's site directories, where the module and NumPy are. When it
  # is the same Python X.Y (the module's ABI), a .pth file in its own site
  # directory appends them (after its own packages), so `python3 -c "import
  # vrths"` works with it too.
  if command -v python3 >/dev/null && [ "$(command -v python3)" != /usr/bin/python3 ] &&
     ! python3 -c "import vrths" 2>/dev/null; then
    sys_ver=$(/usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
    path_ver=$(python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
    if [ "$sys_ver" = "$path_ver" ]; then
      site=$(python3 -c 'import site; print(site.getsitepackages()[0])')
      printf '%s\n' "/usr/local/lib/python$sys_ver/dist-packages" /usr/lib/python3/dist-packages \
        > "$site/vrths-debian-packages.pth"
      echo "setup: $(command -v python3) is not Debian's python3: wrote $site/vrths-debian-packages.pth (Debian's site directories, for vrths and NumPy)"
    else
      echo "setup: note: python3 on PATH is Python $path_ver, the module is built for Debian's $sys_ver: use /usr/bin/python3"
    fi
  fi
fi
"$prefix/bin/vrths" study --out runs/study
echo "setup: installed into $prefix: bin/vrths, share/man/man1/vrths.1 (man vrths),"
echo "  share/bash-completion/completions/vrths, share/vrths/matlab, lib/vrths/plugins, lib, include,"
echo "  the Python module (import vrths); every file is listed in build/install_manifest*.txt"
echo "  (undo: xargs rm -f < build/install_manifest.txt; xargs rm -f < build/install_manifest_python.txt)"
case ":$PATH:" in
  *":$prefix/bin:"*) ;;
  *) echo "setup: note: $prefix/bin is not on PATH: add it (export PATH=$prefix/bin:\$PATH)" ;;
esac
echo "setup: done; the study (runs, figures, report.md) is in runs/study"

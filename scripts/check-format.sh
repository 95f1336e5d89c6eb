#!/usr/bin/env bash
# Checks the project's C++ sources (*.cpp, *.h outside build directories)
# against the checked-in .clang-format with clang-format 14 (Debian
# `clang-format`; other versions format some constructs differently).
# Lists the files that differ and exits 1 if there are any.
#   scripts/check-format.sh          check
#   scripts/check-format.sh --fix    reformat those files in place
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
fix=0
case "${1:-}" in
  "") ;;
  --fix) fix=1 ;;
  *) echo "usage: $0 [--fix]" >&2; exit 2 ;;
esac
command -v "$CLANG_FORMAT" >/dev/null || { echo "check-format: $CLANG_FORMAT not found (scripts/install-deps.sh)" >&2; exit 2; }
version=$("$CLANG_FORMAT" --version)
case "$version" in
  *"version 14."*) ;;
  *) echo "check-format: warning: expected clang-format 14, found: $version" >&2 ;;
esac

mapfile -d '' files < <(find . \( -type d \( -name .git -o -name 'build' -o -name 'build-*' \) -prune \) \
                             -o -type f \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
bad=()
for f in "${files[@]}"; do
  if ! "$CLANG_FORMAT" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    bad+=("${f#./}")
  fi
done
if [ ${#bad[@]} -eq 0 ]; then
  echo "check-format: ${#files[@]} files follow .clang-format"
  exit 0
fi
if [ "$fix" -eq 1 ]; then
  "$CLANG_FORMAT" --style=file -i "${bad[@]}"
  echo "check-format: reformatted ${#bad[@]} of ${#files[@]} files"
  exit 0
fi
printf '  %s\n' "${bad[@]}" >&2
echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format (see one: $CLANG_FORMAT --style=file FILE | diff FILE -; fix all: $0 --fix)" >&2
exit 1

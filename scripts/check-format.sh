#!/usr/bin/env bash
# Checks (or, with --fix, applies) the project's C++ formatting: clang-format
# with the .clang-format of each folder (the core's style at the top, VTK's
# style for the VTK-facing code). Exits non-zero when a file is not formatted.
#
#   bash scripts/check-format.sh [--fix]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
format="${LEAVEN_CLANG_FORMAT:-$(command -v clang-format || command -v clang-format-14 || true)}"
if [ -z "$format" ]; then
  echo "check-format: clang-format not found (scripts/install-deps.sh installs it)" >&2
  exit 2
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.h' '*.cxx' '*.cpp')
else # a source tree without git: every C++ file outside the build folders
  mapfile -t files < <(find Apps Benchmarks Core Examples Filters Plugin Testing -name '*.h' -o -name '*.cxx' -o -name '*.cpp')
fi
if [ "${1:-}" = "--fix" ]; then
  "$format" -i "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
else
  "$format" --dry-run --Werror "${files[@]}"
  echo "check-format: ${#files[@]} files formatted as .clang-format says"
fi

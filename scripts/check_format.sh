#!/usr/bin/env bash
# Fails when a C++ file differs from .clang-format (fix with: scripts/check_format.sh --fix).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.h')
[ ${#files[@]} -gt 0 ] || exit 0
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/sa_format.log; then
  grep -E '^[^ ].*: (error|warning)' /tmp/sa_format.log | cut -d: -f1 | sort -u | sed 's/^/format: /'
  echo "format: run scripts/check_format.sh --fix" >&2
  exit 1
fi
echo "format: ${#files[@]} files clean"

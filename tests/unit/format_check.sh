#!/usr/bin/env bash
# Every C++ file of the repository is formatted with the root .clang-format.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v clang-format >/dev/null 2>&1 || {
  echo "clang-format not found: install the Debian package clang-format (deploy/debian-packages.txt)"; exit 1; }
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find common services tools tests -name '*.[ch]pp')
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not formatted (run clang-format -i):\n'; printf '  %s\n' "${bad[@]}"; exit 1
fi
echo "all C++ files formatted"

#!/usr/bin/env bash
# Every C++ file of the repository is formatted with the root .clang-format.
set -euo pipefail
cd "$(dirname "$0")/../.."
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find common services tools tests -name '*.[ch]pp')
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not formatted (run clang-format -i):\n'; printf '  %s\n' "${bad[@]}"; exit 1
fi
echo "all C++ files formatted"

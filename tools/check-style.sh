#!/bin/sh
# The tree's style, as CI checks it: every tracked C++ file formatted by .clang-format (with
# clang-format 14, Debian 12's: other versions format some constructs differently, so with
# another version the format check is skipped, saying so), and every shell script clean under
# the shellcheck linter. Exit 0 when both pass, 1 when either finds something (listed), 2 when a
# tool is missing.
#
#   tools/check-style.sh
set -eu
cd "$(dirname -- "$0")/.."

status=0
format=""
for candidate in clang-format-14 clang-format; do
  if command -v "$candidate" >/dev/null 2>&1; then format=$candidate; break; fi
done
[ -n "$format" ] || { echo "check-style: no clang-format (apt-get install clang-format)"; exit 2; }
version=$("$format" --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [ "$version" = 14 ]; then
  # third_party/ is vendored as published.
  files=$(git ls-files '*.cpp' '*.h' | grep -v '^third_party/')
  # shellcheck disable=SC2086 # the file names have no spaces
  if ! out=$("$format" --dry-run --Werror $files 2>&1); then
    echo "check-style: not formatted (run: $format -i FILE):"
    printf '%s\n' "$out" | grep 'error:' | cut -d: -f1 | sort -u | sed 's/^/  /'
    status=1
  else
    echo "check-style: $(printf '%s\n' "$files" | wc -l) C++ files formatted ($format $version)"
  fi
else
  echo "check-style: format check skipped: $format is version $version, the tree is formatted with 14"
fi

command -v shellcheck >/dev/null 2>&1 || { echo "check-style: no shellcheck (apt-get install shellcheck)"; exit 2; }
scripts=$({
  git ls-files '*.sh'
  echo .ci/run
  for f in $(git ls-files | grep -v '\.'); do
    head -n 1 "$f" 2>/dev/null | grep -q '^#!.*sh' && echo "$f"
  done
} | sort -u)
# shellcheck disable=SC2086
if ! shellcheck $scripts; then
  status=1
else
  echo "check-style: $(printf '%s\n' "$scripts" | wc -l) shell scripts clean under shellcheck"
fi
exit $status

#!/usr/bin/env bash
# format_test.sh SRC_DIR: every C source and header of the tree is as
# clang-format formats it with the tree's .clang-format (a reformatted file
# would mix style changes into the next real change). Exit 77 (skipped)
# without clang-format.
set -u
src=$1
command -v clang-format >/dev/null 2>&1 || {
  echo "skip: no clang-format"
  exit 77
}
cd "$src" || exit 1
files=$(find include src tests bench python examples -name '*.[ch]' \
  -not -path 'tests/fuzz/corpus*' | sort)
bad=0
for f in $files; do
  if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "FAIL: $f is not as clang-format writes it (clang-format -i $f)"
    bad=$((bad + 1))
  fi
done
n=$(echo "$files" | wc -l)
echo "format: $((n - bad)) of $n files formatted"
[ $bad -eq 0 ]

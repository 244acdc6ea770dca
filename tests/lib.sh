# lib.sh: what the whole-program tests share (sourced, not run): the pass
# and fail counters and their lines, and the comparisons of run directories.

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }

# same_outputs A B: every output but the records of how the run was made
# (run.json, config.ini: the engine, checkpoint-every) and the checkpoints
# is byte-identical, and both hold the same set of them.
same_outputs() {
  local a=$1 b=$2 f la lb
  la=$(cd "$a" && ls | grep -vE '^(run\.json|config\.ini|checkpoint.*)$')
  lb=$(cd "$b" && ls | grep -vE '^(run\.json|config\.ini|checkpoint.*)$')
  [ "$la" = "$lb" ] || { echo "  file sets differ: $(echo $la) | $(echo $lb)"; return 1; }
  for f in $la; do
    cmp -s "$a/$f" "$b/$f" || { echo "  $f differs"; return 1; }
  done
  return 0
}

# one_error_line FILE NEEDLE: exactly one stderr line, an error with NEEDLE.
one_error_line() {
  [ "$(wc -l <"$1")" -eq 1 ] && grep -q '^drumca: error:' "$1" && grep -qF -- "$2" "$1"
}

# status_of DIR: the status in DIR/run.json.
status_of() { sed -n 's/.*"status":[[:space:]]*"\([a-z]*\)".*/\1/p' "$1/run.json" 2>/dev/null; }

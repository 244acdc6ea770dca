#!/usr/bin/env bash
# completion_test.sh BIN WORKDIR BUILT_DIR: the shell completion scripts
# (drumca completion bash|zsh, and the ones the build wrote into
# BUILT_DIR for cmake --install): bash completes commands, every option of
# drumca run --help and the named values, called as bash-completion calls
# it (COMP_WORDS, COMP_CWORD, then COMPREPLY); zsh's script names every
# option too.
set -u
BIN=$1
WORK=$2
BUILT=$3
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }

"$BIN" completion bash >drumca.bash && "$BIN" completion zsh >drumca.zsh &&
  ok "drumca completion bash, zsh" || bad "drumca completion exited $?"
cmp -s drumca.bash "$BUILT/drumca" && cmp -s drumca.zsh "$BUILT/_drumca" &&
  ok "the built scripts are the program's" ||
  bad "$BUILT/drumca or _drumca differs from drumca completion"
bash -n drumca.bash && ok "bash reads the script" || bad "bash -n drumca.bash"
if command -v zsh >/dev/null; then
  zsh -n drumca.zsh && ok "zsh reads the script" || bad "zsh -n drumca.zsh"
fi

# complete WORD...: the words bash offers for the last WORD of the line
# "drumca WORD...", one per line, sorted.
complete_line() {
  bash -c 'source ./drumca.bash
    COMP_WORDS=(drumca "$@"); COMP_CWORD=$#
    _drumca
    printf "%s\n" "${COMPREPLY[@]}"' bash "$@" | sort
}
[ "$(complete_line run --fb)" = "--fbb" ] && ok "run --fb<TAB>: --fbb" ||
  bad "run --fb<TAB>: '$(complete_line run --fb | tr '\n' ' ')'"
[ "$(complete_line run --f | grep -c '^--f[ab][ab]$')" -eq 3 ] &&
  ok "run --f<TAB>: the three frictions" ||
  bad "run --f<TAB>: '$(complete_line run --f | tr '\n' ' ')'"
[ "$(complete_line r | tr '\n' ' ')" = "reproduce resume run " ] &&
  ok "r<TAB>: the commands" || bad "r<TAB>: '$(complete_line r | tr '\n' ' ')'"
[ "$(complete_line run --end-wall p)" = "periodic" ] &&
  ok "run --end-wall p<TAB>: periodic" ||
  bad "run --end-wall p<TAB>: '$(complete_line run --end-wall p)'"
[ "$(complete_line run --preset '' | tr '\n' ' ')" = "default literal printed " ] &&
  ok "run --preset <TAB>: the presets" ||
  bad "run --preset <TAB>: '$(complete_line run --preset '' | tr '\n' ' ')'"
[ "$(complete_line run --nx 10 --engine '' | tr '\n' ' ')" = "event fast reference " ] &&
  ok "run --engine <TAB>: the engines" ||
  bad "run --engine <TAB>: '$(complete_line run --nx 10 --engine '' | tr '\n' ' ')'"
[ "$(complete_line completion '' | tr '\n' ' ')" = "bash zsh " ] &&
  ok "completion <TAB>: the shells" || bad "completion <TAB>: '$(complete_line completion '')'"

# Every option of drumca run --help completes, in bash and in zsh.
"$BIN" run --help >help.txt
complete_line run -- >offered.txt
missing="" n=0
for o in $(sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p' help.txt); do
  n=$((n + 1))
  grep -qx -- "$o" offered.txt || missing="$missing bash:$o"
  grep -qF -- "'$o[" drumca.zsh || missing="$missing zsh:$o"
done
[ -z "$missing" ] && [ "$n" -ge 30 ] &&
  ok "every option of run --help completes ($n)" ||
  bad "options of run --help that do not complete ($n):$missing"

"$BIN" completion fish >out.txt 2>err.txt
rc=$?
[ $rc -eq 2 ] && [ ! -s out.txt ] && [ "$(wc -l <err.txt)" -eq 1 ] &&
  grep -q "^drumca: error: completion: 'fish' is not one of: bash, zsh" err.txt &&
  ok "an unknown shell" || bad "completion fish (rc=$rc: $(cat err.txt))"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

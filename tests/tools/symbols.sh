#!/usr/bin/env bash
# symbols.sh FILE MUST MUST_NOT: FILE's symbols (nm -C) match the regex MUST and not
# the regex MUST_NOT. Checks what a binary links in, e.g. that a plugin carries no
# training code.
set -euo pipefail
syms=$(nm -C "$1")
grep -qE "$2" <<<"$syms" || { echo "$1 has no symbol matching '$2'"; exit 1; }
if grep -E "$3" <<<"$syms" | head -5; then echo "$1 links what it must not: '$3'"; exit 1; fi
echo "$1: has '$2', nothing of '$3'"

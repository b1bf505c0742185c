#!/usr/bin/env bash
# Every exported symbol of libbeadmill carries the bm_ prefix.
set -euo pipefail
BM=$1
LIB=$(dirname "$BM")/libbeadmill.a
# (a sanitizer build adds __odr_asan.NAME beside each exported variable NAME:
# the name that counts is NAME)
bad=$(nm -g --defined-only "$LIB" | awk 'NF==3 && $2 ~ /[TDBRC]/ {print $3}' | sed 's/^__odr_asan\.//' | grep -v '^bm_' || true)
total=$(nm -g --defined-only "$LIB" | awk 'NF==3 && $2 ~ /[TDBRC]/' | wc -l)
if [ -n "$bad" ]; then echo "exported without bm_: $bad"; echo "cli_symbols: 0 passed, 1 failed"; exit 1; fi
echo "  $total exported symbols, all bm_"
echo "cli_symbols: 1 passed, 0 failed"

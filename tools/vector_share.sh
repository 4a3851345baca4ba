#!/bin/bash
# Which of a benchmark's hot functions run in vectors: samples it with `perf record`
# (cpu-clock, which a VM without hardware counters has too) and prints, for its hottest
# functions, the share of their samples on packed vector instructions (ymm / zmm registers,
# or packed xmm ones) and on scalar floating-point ones (…sd / …ss). A kernel that the README
# says runs in vectors but shows mostly scalar samples has lost its vectorisation.
#
#   tools/vector_share.sh BINARY FILTER [FUNCTIONS]
#   tools/vector_share.sh build/release/bench/bench_fluid 'BM_adi_sweep_y<1>/n:1024/threads:1/'
#
# FUNCTIONS: how many of the hottest functions to show (default 4). The benchmark's own set-up
# and probes (memset, page faults, the triad and clock probes) are left out. Needs perf
# (Debian: apt-get install linux-perf).
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
bin=$1 filter=$2 top=${3:-4}
command -v perf > /dev/null || { echo "vector_share.sh: perf not found (apt-get install linux-perf)" >&2; exit 2; }
[ -x "$bin" ] || { echo "vector_share.sh: $bin: not an executable" >&2; exit 2; }
data=$(mktemp /tmp/vector_share.XXXXXX)
trap 'rm -f "$data"' EXIT
perf record -q -e cpu-clock -o "$data" "$bin" --benchmark_filter="$filter" \
  --benchmark_min_time=0.5 > /dev/null 2>&1
printf '%8s %8s %8s  %s\n' samples packed scalar function
perf report -i "$data" --stdio --no-children 2>/dev/null | grep -v '^#' | grep '%' |
  grep -v -E '\[k\]|libc\.so|triad|add_chain|add_streams|roofline' | head -n "$top" |
  while read -r share _ _ _ sym; do
    perf annotate -i "$data" --stdio -s "$sym" 2>/dev/null | awk -v share="$share" -v sym="$sym" '
      /^ +[0-9.]+ +:/ {
        w = $1 + 0
        if ($0 ~ /(ymm|zmm)/ || $0 ~ /v[a-z0-9]+p[ds][ \t].*xmm/) packed += w
        else if ($0 ~ /v[a-z0-9]+s[ds][ \t]/) scalar += w
      }
      END { printf "%8s %7.1f%% %7.1f%%  %s\n", share, packed, scalar, substr(sym, 1, 100) }'
  done

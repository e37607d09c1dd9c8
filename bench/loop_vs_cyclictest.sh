#!/usr/bin/env bash
# The control loop's wake-up latency beside cyclictest's (Debian rt-tests) in one run: at the same
# period and priority, alternating ROUNDS short runs of each so that both see the same machine
# (a shared or virtual machine drifts by several times over minutes), summing each side's
# per-microsecond histograms, then the p99 of each and their ratio. Needs root (or CAP_SYS_NICE
# and a memlock limit) for SCHED_FIFO and mlockall.
#
#   bench/loop_vs_cyclictest.sh [SECONDS_EACH] [PERIOD_US] [PRIORITY] [ROUNDS]
set -euo pipefail
seconds=${1:-60}
period=${2:-1000}
prio=${3:-80}
rounds=${4:-6}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
archangel=${ARCHANGEL:-$here/build/release/archangel}
command -v cyclictest >/dev/null || { echo "cyclictest is missing: apt-get install rt-tests" >&2; exit 1; }
[ -x "$archangel" ] || { echo "$archangel is missing: build first (tools/setup.sh demo)" >&2; exit 1; }
per_round=$(awk -v s="$seconds" -v r="$rounds" 'BEGIN { printf "%.3f", s / r }')
loops=$(awk -v s="$per_round" -v p="$period" 'BEGIN { printf "%d", s * 1e6 / p }')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "$rounds rounds of ${per_round} s each:"
echo "  cyclictest -m -p $prio -i $period -l $loops -q -h 10000"
echo "  archangel bench-loop --period-us $period --seconds $per_round --priority $prio --histogram-us FILE"
for r in $(seq "$rounds"); do
  # Its histogram lines, plus the samples past 10 ms ("# Histogram Overflows") in the last bin.
  cyclictest -m -p "$prio" -i "$period" -l "$loops" -q -h 10000 |
    awk '/^[0-9]+ / { print } /# Histogram Overflows/ { print 10000, $4 + 0 }' >"$work/ct.$r"
  "$archangel" bench-loop --period-us "$period" --seconds "$per_round" --priority "$prio" \
    --histogram-us "$work/bh.$r" >"$work/bl.$r.txt"
done

# "<us> <count>" lines of several runs -> "p50 p99 max count" of their sum.
summary() {
  awk '{ n[$1+0] += $2+0; total += $2+0; if ($2+0 > 0 && $1+0 > max) max = $1+0 }
       END { c = 0; p50 = -1; p99 = -1
             for (us = 0; us <= max; us++) { c += n[us]; if (p50 < 0 && c >= 0.5 * total) p50 = us; if (p99 < 0 && c >= 0.99 * total) p99 = us }
             print p50, p99, max, total }' "$@"
}
read -r ct50 ct99 ctmax ctn <<<"$(summary "$work"/ct.*)"
read -r bl50 bl99 blmax bln <<<"$(summary "$work"/bh.*)"
misses=$(grep -ho '[0-9]* deadline misses' "$work"/bl.*.txt | awk '{ s += $1 } END { print s + 0 }')
printf 'cyclictest: %7d samples  p50 %5d us  p99 %5d us  max %6d us\n' "$ctn" "$ct50" "$ct99" "$ctmax"
printf 'bench-loop: %7d samples  p50 %5d us  p99 %5d us  max %6d us  (%d deadline misses)\n' "$bln" "$bl50" "$bl99" "$blmax" "$misses"
awk -v a="$bl99" -v b="$ct99" 'BEGIN { if (b > 0) printf "bench-loop p99 / cyclictest p99: %.2f  (goal <= 1.10)\n", a / b }'

#!/usr/bin/env bash
# The README's scaling table: `dynapack synth` animations of 10K, 100K and
# 1M vertices (temperature and velocity arrays at rel 1e-3, 12 bits),
# encoded and decoded (`decode --format null`) with 1 thread and one piece,
# then with 2 threads and 4 pieces (threads only help a file of pieces).
# Times are the median of RUNS runs; peak RSS from /usr/bin/time -v; ns per
# vertex-frame = time / (vertices x frames).
#   Tools/bench/scaling.sh [BUILD_DIR] [RUNS]     (default build, 3)
#   FRAMES_1M=300 SIZES="10000 100000 1000000" to change the cases.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
runs=${2:-3}
dynapack=$build/Tools/dynapack
sizes=${SIZES:-"10000 100000 1000000"}
[ -x "$dynapack" ] || { echo "no $dynapack: build first" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "needs /usr/bin/time (Debian: time)" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/dynapack-scaling-XXXXXX")
trap 'rm -rf "$work"' EXIT

# frames for N vertices: 300 at 10K and 100K, FRAMES_1M (300) at 1M.
frames_for() { if [ "$1" -ge 1000000 ]; then echo "${FRAMES_1M:-300}"; else echo 300; fi; }

# measure OUT COMMAND...: runs it RUNS times; sets `seconds` (median
# elapsed) and `peak_kb` (largest maximum resident set).
measure() {
  local times=() peak=0 log=$work/time.log
  for ((r = 0; r < runs; ++r)); do
    /usr/bin/time -v -o "$log" "$@" > /dev/null
    times+=("$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + p[i]; print s}' "$log")")
    local kb; kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
    [ "$kb" -gt "$peak" ] && peak=$kb
  done
  seconds=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
  peak_kb=$peak
}

echo "| vertices | frames | threads, pieces | bytes | encode s | ns/vertex-frame | encode peak MB (frames) | decode s | ns/vertex-frame | decode peak MB (frames) |"
echo "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|"
for n in $sizes; do
  f=$(frames_for "$n")
  for setting in "1 1" "2 4"; do
    set -- $setting
    threads=$1 pieces=$2 out=$work/synth-$n-$pieces.dpk
    measure "$dynapack" synth --vertices "$n" --frames "$f" --array-tolerance '*=rel:1e-3' \
      --threads "$threads" --pieces "$pieces" -o "$out" -q
    enc_s=$seconds enc_kb=$peak_kb
    # The grid's vertex count, as the file has it.
    v=$("$dynapack" info "$out" --json | sed 's/.*"vertices": \([0-9]*\).*/\1/')
    bytes=$(stat -c %s "$out")
    measure "$dynapack" decode "$out" --format null --threads "$threads" -q
    dec_s=$seconds dec_kb=$peak_kb
    # One float32 frame: positions, temperature and velocity, 28 bytes a vertex.
    awk -v v="$v" -v f="$f" -v t="$threads" -v p="$pieces" -v b="$bytes" -v es="$enc_s" -v ek="$enc_kb" \
        -v ds="$dec_s" -v dk="$dec_kb" 'BEGIN {
      frame = 28 * v; vf = v * f
      printf "| %d | %d | %d, %d | %d | %.2f | %.0f | %.0f (%.1f) | %.2f | %.0f | %.0f (%.1f) |\n",
             v, f, t, p, b, es, 1e9 * es / vf, ek / 1024, ek * 1024 / frame, ds, 1e9 * ds / vf,
             dk / 1024, dk * 1024 / frame }'
  done
done

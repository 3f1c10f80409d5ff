#!/usr/bin/env bash
# Runs every fuzz target of a DYNAPACK_BUILD_FUZZERS build for a while, two
# at a time, each on a fresh corpus beside a copy of its seeds, and fails
# when one finds anything (a crash, a sanitizer report, a broken check, a
# leak, an input slower than -timeout or an allocation over the limit).
# What each found is left in $BUILD/Testing/Fuzz/runs/artifacts/<target>/;
# keep it in Testing/Fuzz/regressions/<target>/ once fixed (README.md).
#   Testing/Fuzz/run_fuzzers.sh BUILD [SECONDS [TARGET...]]
set -euo pipefail
build=$(cd "$1" && pwd)
seconds=${2:-60}
shift $(( $# < 2 ? $# : 2 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(decoder cells array_chunks obj roundtrip)
bin=$build/Testing/Fuzz
runs=$bin/runs
rm -rf "$runs"
mkdir -p "$runs"
"$bin/dynapack_fuzz_seeds" "$runs/seeds"

fuzz() {
  local target=$1
  mkdir -p "$runs/corpus/$target" "$runs/artifacts/$target"
  # The allocation limit makes a header that claims huge counts a finding
  # instead of a slow swap; the timeout does the same for a hang.
  set +e
  "$bin/dynapack_fuzz_$target" -max_total_time="$seconds" -rss_limit_mb=1024 -malloc_limit_mb=1024 \
    -timeout=10 -max_len=8192 -print_final_stats=1 -artifact_prefix="$runs/artifacts/$target/" \
    "$runs/corpus/$target" "$runs/seeds/$target" > "$runs/$target.log" 2>&1
  echo $? > "$runs/$target.rc"
}

for target in "${targets[@]}"; do
  fuzz "$target" &
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done
done
wait

failed=0
for target in "${targets[@]}"; do
  log=$runs/$target.log
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  coverage=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 || true)  # none when it crashed at once
  echo "fuzz $target: ${execs:-?} runs in ${seconds}s, ${coverage:-no coverage line}"
  if [ "$(cat "$runs/$target.rc")" != 0 ]; then
    failed=$((failed + 1))
    echo "fuzz $target FAILED; the report, then what it found:"
    grep -v -E '^#[0-9]+' "$log" | tail -60
    ls -l "$runs/artifacts/$target"
  fi
done
echo "fuzz targets: $(( ${#targets[@]} - failed )) passed, $failed failed"
[ "$failed" = 0 ]

#!/usr/bin/env bash
# The main job on the bundled sample: installs what is missing, builds,
# encodes Data/chicken-40.tar.xz, decodes it, prints size and error.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
DYNAPACK_CORE_ONLY=${DYNAPACK_CORE_ONLY:-1} "$here/Tools/setup.sh"
bin="${BUILD_DIR:-$here/build}/Tools/dynapack"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
tar -xJf "$here/Data/chicken-40.tar.xz" -C "$work"
"$bin" encode "$work/chicken-40" -o "$work/chicken-40.dpk" --bits 12 --predictor elp
"$bin" decode "$work/chicken-40.dpk" -o "$work/decoded"
"$bin" info "$work/chicken-40.dpk"
"$bin" compare "$work/chicken-40" "$work/chicken-40.dpk"
raw=$(( 40 * 3030 * 3 * 4 ))
echo "raw float32: $raw bytes; ratio $(awk -v r=$raw -v b=$(stat -c %s "$work/chicken-40.dpk") 'BEGIN{printf "%.1f", r/b}'):1"

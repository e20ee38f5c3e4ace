#!/bin/sh
# ctest "foxglove: smx convert --foxglove read by Foxglove's decoders": a sample recording (smx messages
# only) converted, then every schema parsed and every message decoded with @foxglove/omgidl-parser and
# @foxglove/omgidl-serialization, each view compared with its smx message (tests/mcap/check_foxglove.js);
# the converted file converted again adds no second view. Exit 77 (ctest: skipped) when node or the
# node modules (tools/setup.sh installs them into <build>/node) are missing.
#   check_convert.sh <smx> <smx_foxglove_sample> <check_foxglove.js> <node_modules> <work dir>
set -eu
smx=$1 sample=$2 js=$3 modules=$4 dir=$5
command -v node >/dev/null || { echo "SKIPPED: no node on PATH (tools/setup.sh installs it)"; exit 77; }
for m in @mcap/core @foxglove/omgidl-parser @foxglove/omgidl-serialization; do
  [ -d "$modules/$m" ] || { echo "SKIPPED: $modules/$m is missing (tools/setup.sh installs it)"; exit 77; }
done
rm -rf "$dir" && mkdir -p "$dir"
"$sample" "$dir/in.mcap"
"$smx" convert "$dir/in.mcap" -o "$dir/out.mcap" --foxglove
NODE_PATH="$modules" node "$js" "$dir/out.mcap" --expect-views 6
out=$("$smx" convert "$dir/out.mcap" -o "$dir/again.mcap" --foxglove)
echo "$out"
echo "$out" | grep -q "0 Foxglove view messages added" || { echo "FAILED: a second convert added views"; exit 1; }
NODE_PATH="$modules" node "$js" "$dir/again.mcap" --expect-views 6
rm -rf "$dir"
echo "PASSED"

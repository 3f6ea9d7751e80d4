#!/usr/bin/env bash
# template_test.sh BUILD_DIR TEMPLATE_DIR SCRATCH_DIR CMAKE SOURCE_DIR
set -euo pipefail
build=$1 template=$2 scratch=$3 cmake=$4 source=$5
rm -rf "$scratch"
mkdir -p "$scratch"
"$cmake" --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
"$cmake" -S "$template" -B "$scratch/plugin" -G Ninja -DCMAKE_PREFIX_PATH="$scratch/prefix" \
  > "$scratch/configure.log"
"$cmake" --build "$scratch/plugin" > "$scratch/build.log"
listing=$(VILOG_PLUGIN_PATH= LD_LIBRARY_PATH="$scratch/prefix/lib" \
  "$scratch/prefix/bin/vilog" plugins --path "$scratch/plugin")
echo "$listing"
grep -q "max_share" <<< "$listing" || { echo "FAIL: max_share not listed"; exit 1; }
params=$(LD_LIBRARY_PATH="$scratch/prefix/lib" \
  "$scratch/prefix/bin/vilog" plugins --path "$scratch/plugin" --params max_share)
echo "$params"
grep -q "share" <<< "$params" || { echo "FAIL: parameter 'share' not shown"; exit 1; }
# The plugin's own conformance test: the installed kit (libvilog_conformance.so, vilog::conformance).
"$scratch/plugin/my_policy_conformance" "$scratch/plugin/libmy_policy.so" > "$scratch/conformance.log" \
  || { cat "$scratch/conformance.log"; echo "FAIL: the template's conformance test"; exit 1; }
grep -q "PASS  policy.keeps_imu_and_prior" "$scratch/conformance.log" \
  || { cat "$scratch/conformance.log"; echo "FAIL: the kit did not run the policy checks"; exit 1; }
# The installed kit runs a sensor on its fixture too (the in-tree imu found beside the kit).
"$scratch/plugin/my_policy_conformance" "$scratch/prefix/lib/vilog/plugins/libvilog_plugin_gnss.so" \
  "$source/configs/conformance/gnss.yaml" > "$scratch/sensor_conformance.log" \
  || { cat "$scratch/sensor_conformance.log"; echo "FAIL: the installed kit on the gnss fixture"; exit 1; }
grep -q "PASS  sensor.factors.zero_residual" "$scratch/sensor_conformance.log" \
  || { cat "$scratch/sensor_conformance.log"; echo "FAIL: the sensor checks did not run"; exit 1; }
# Only the kit's public API is exported: its copy of the kernel stays hidden.
if nm -D --defined-only "$scratch/prefix/lib/libvilog_conformance.so" | grep -q "vilog6kernel"; then
  echo "FAIL: libvilog_conformance.so exports kernel symbols"; exit 1
fi
# The installed plugins are found from the install's default folder, with no --path.
installed=$(LD_LIBRARY_PATH="$scratch/prefix/lib" "$scratch/prefix/bin/vilog" plugins)
grep -q "chi2" <<< "$installed" || { echo "FAIL: installed chi2 not found"; exit 1; }
echo "PASS"

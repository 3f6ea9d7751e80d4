#!/usr/bin/env bash
# include_boundaries.sh SOURCE_DIR: fails listing every #include that crosses a boundary.
# Heavy headers (PCL, OpenCV: ~6 s a translation unit here) stay out of everything widely
# included: the SDK's headers (public and source), the conformance kit's and the kernel's.
# Kernel .cpp files and plugins may include them. The SDK is the bottom floor: nothing under
# sdk/ includes the kernel or the conformance kit (which runs plugins through the kernel), and
# the kit's public headers, installed for plugin authors, include nothing of the kernel.
set -u
cd "$1" || exit 2
status=0
headers=(--include='*.h' --include='*.hh' --include='*.hpp' --include='*.hxx' --include='*.inl')
check() {  # check DESCRIPTION PATTERN [--headers] PATHS...
  local what=$1 pattern=$2
  shift 2
  local only=()
  if [ "${1:-}" = "--headers" ]; then
    only=("${headers[@]}")
    shift
  fi
  local path
  for path in "$@"; do  # a checked folder that moved would otherwise pass silently
    if [ ! -d "$path" ]; then
      echo "FAIL: $what: folder $path does not exist (update tests/architecture/include_boundaries.sh)"
      status=1
    fi
  done
  local hits
  hits=$(grep -rnE "${only[@]}" "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($pattern)" "$@" 2>/dev/null)
  if [ -n "$hits" ]; then
    echo "FAIL: $what"
    echo "$hits"
    status=1
  fi
}
check "the SDK's public headers include Ceres, PCL or OpenCV" \
  "ceres/|pcl/|opencv2?/" sdk/include
check "an SDK or conformance-kit header (sdk/include, sdk/src, conformance) includes PCL or OpenCV" \
  "pcl/|opencv2?/" --headers sdk/include sdk/src conformance
check "a kernel header includes PCL or OpenCV (only the kernel's .cpp files may)" \
  "pcl/|opencv2?/" --headers framework/src
kernel="(config|plugin_host|state|graph|pipeline|output|eval|logging|policy|app)/"
check "a plugin includes a kernel header (only sdk/include is a plugin's API)" \
  "$kernel" plugins
kit_internal="vilog/conformance/(factor_checks|factor_set_generator|library_checks|parameter_checks|policy_checks|sensor_checks|source_checks|source_fixture|stream_digest)\\.h"
check "something under sdk/ includes a kernel header or an internal one of the conformance kit (sdk/ depends on nothing of the kernel)" \
  "$kernel|$kit_internal" sdk
check "the SDK (sdk/include, sdk/src) includes the conformance kit (the kit depends on the SDK, not back)" \
  "vilog/conformance/" sdk/include sdk/src
check "a public header of the conformance kit (installed) includes a kernel header or an internal one of the kit" \
  "$kernel|$kit_internal" conformance/include
check "the kernel or the kit includes a plugin's header" \
  "(policy_|source_|imu/|gnss/|camera/|lidar/).*\\.h" framework/src sdk/src conformance
[ $status -eq 0 ] && echo "PASS: include boundaries hold"
exit $status

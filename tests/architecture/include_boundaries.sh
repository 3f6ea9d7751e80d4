#!/usr/bin/env bash
# include_boundaries.sh SOURCE_DIR: fails listing every #include that crosses a boundary.
set -u
cd "$1" || exit 2
status=0
check() {  # check DESCRIPTION PATTERN PATHS...
  local what=$1 pattern=$2
  shift 2
  local hits
  hits=$(grep -rnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($pattern)" "$@" 2>/dev/null)
  if [ -n "$hits" ]; then
    echo "FAIL: $what"
    echo "$hits"
    status=1
  fi
}
check "the SDK's public headers include Ceres, PCL or OpenCV" \
  "ceres/|pcl/|opencv2?/" sdk/include
check "a plugin includes a kernel header (only sdk/include is a plugin's API)" \
  "(config|plugin_host|state|graph|pipeline|output|eval|logging|app)/" plugins
check "the kernel includes a plugin's header" \
  "(policy_|source_|imu/|gnss/|camera/|lidar/).*\\.h" framework/src sdk/src
[ $status -eq 0 ] && echo "PASS: include boundaries hold"
exit $status

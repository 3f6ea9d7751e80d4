#!/usr/bin/env bash
# include_boundaries.sh SOURCE_DIR: fails listing every #include that crosses a boundary.
# Heavy headers (PCL, OpenCV: ~6 s a translation unit here) stay out of everything widely
# included: the SDK's headers (public, source and conformance kit) and the kernel's headers.
# Kernel .cpp files and plugins may include them.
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
check "an SDK header (sdk/include, sdk/src, sdk/conformance) includes PCL or OpenCV" \
  "pcl/|opencv2?/" --headers sdk/include sdk/src sdk/conformance
check "a kernel header includes PCL or OpenCV (only the kernel's .cpp files may)" \
  "pcl/|opencv2?/" --headers framework/src
check "a plugin includes a kernel header (only sdk/include is a plugin's API)" \
  "(config|plugin_host|state|graph|pipeline|output|eval|logging|app)/" plugins
check "the kernel includes a plugin's header" \
  "(policy_|source_|imu/|gnss/|camera/|lidar/).*\\.h" framework/src sdk/src
[ $status -eq 0 ] && echo "PASS: include boundaries hold"
exit $status

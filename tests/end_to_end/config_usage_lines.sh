#!/usr/bin/env bash
# config_usage_lines.sh VILOG SOURCE_DIR WORK_DIR: runs every usage line that a config under
# configs/ shows in its comments (`#   vilog ...`), as written but for the program's path, the
# configs' folder, the build folder (a word starting `build/`: the build VILOG is in, e.g. the
# plugin libraries of `vilog check-plugin build/plugins/...`) and a shortened duration (appended
# --set source.duration_s=20, which wins over an earlier one), from WORK_DIR. Fails naming each
# line that does not exit 0.
set -u
vilog=$1 src=$2 work=$3
build=$(cd "$(dirname "$vilog")/.." && pwd) || exit 2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 2
status=0 count=0
while IFS= read -r hit; do
  file=${hit%%:*}
  rest=${hit#*:}
  line=${rest%%:*}
  text=${rest#*:}
  command=$(printf '%s' "$text" | sed -E 's/^#[[:space:]]*vilog[[:space:]]+//')
  command=${command//configs\//$src/configs/}
  command=$(printf '%s' "$command" | sed -E "s#(^|[[:space:]])build/#\\1$build/#g")
  count=$((count + 1))
  # shellcheck disable=SC2086  # the usage line is a command line: split it as a shell would
  if ! eval "\"$vilog\" $command --set source.duration_s=20" > out.log 2>&1; then
    echo "FAIL: $file:$line: vilog $command"
    tail -5 out.log
    status=1
  fi
done < <(cd "$src" && grep -rnE '^#[[:space:]]+vilog[[:space:]]' configs --include='*.yaml')
[ "$count" -gt 0 ] || { echo "FAIL: no usage line found under $src/configs"; exit 1; }
[ $status -eq 0 ] && echo "PASS: $count usage lines run"
exit $status

#!/usr/bin/env bash
# plugin_sources_compiled_once.sh SOURCE_DIR BINARY_DIR: reads the build's compile_commands.json
# and fails unless every plugin source (plugins/*/*.cpp, and the sources the plugins generate in
# BINARY_DIR/plugins) is compiled exactly once, with the settings a plugin needs (-fPIC,
# -fvisibility=hidden, -fno-gnu-unique). Tests link the plugins' object libraries
# (vilog_add_plugin_objects) instead of compiling their sources again.
# Exit 77 (skipped) when the generator writes no compile_commands.json.
set -u
src=$(cd "$1" && pwd) || exit 2
bin=$(cd "$2" && pwd) || exit 2
db=$bin/compile_commands.json
if [ ! -f "$db" ]; then
  echo "SKIP: $db not found (CMAKE_EXPORT_COMPILE_COMMANDS needs the Ninja or Makefile generator)"
  exit 77
fi
# One line per compile: FILE<tab>COMMAND, for the files under the two plugin folders.
compiles=$(awk -v src="$src/plugins/" -v bin="$bin/plugins/" '
  /^  "command": / { command = $0 }
  /^  "file": / {
    file = $0
    sub(/^  "file": "/, "", file); sub(/",?$/, "", file)
    if (index(file, src) == 1 || index(file, bin) == 1) print file "\t" command
  }' "$db")
status=0
expected=$( (ls "$src"/plugins/*/*.cpp; cut -f1 <<< "$compiles" | grep "^$bin/plugins/") | sort -u)
while IFS= read -r file; do
  [ -n "$file" ] || continue
  n=$(cut -f1 <<< "$compiles" | grep -cxF "$file")
  if [ "$n" -ne 1 ]; then
    echo "FAIL: $file is compiled $n times (expected once: link the plugin's object library)"
    status=1
  fi
done <<< "$expected"
while IFS=$'\t' read -r file command; do
  [ -n "$file" ] || continue
  for flag in -fPIC -fvisibility=hidden -fno-gnu-unique; do
    if ! grep -qF -- " $flag " <<< "$command "; then
      echo "FAIL: $file is compiled without $flag"
      status=1
    fi
  done
done <<< "$compiles"
[ $status -eq 0 ] && echo "PASS: $(wc -l <<< "$expected") plugin sources, each compiled once with the plugin settings"
exit $status

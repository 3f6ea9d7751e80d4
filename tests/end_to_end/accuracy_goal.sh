#!/usr/bin/env bash
# accuracy_goal.sh VILOG CONFIG OUT MAX_ATE_M MAX_ARE_DEG: runs CONFIG and checks summary.json.
set -euo pipefail
vilog=$1 config=$2 out=$3 max_ate=$4 max_are=$5
"$vilog" run "$config" --out "$out"
python3 - "$out/summary.json" "$max_ate" "$max_are" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ate, are = s["ate_m"], s["are_deg"]
print(f"ate_m {ate} (goal <= {sys.argv[2]}), are_deg {are} (goal <= {sys.argv[3]}), "
      f"ate_m_noalign {s['ate_m_noalign']}, realtime_factor {s['realtime_factor']}")
sys.exit(0 if ate is not None and are is not None and ate <= float(sys.argv[2])
         and are <= float(sys.argv[3]) else 1)
PY

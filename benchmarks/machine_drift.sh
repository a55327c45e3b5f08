#!/usr/bin/env bash
# Does this machine's speed drift? Every `interval` seconds, `samples` times: the load average,
# the clock (BM_machine_clock) and the gerstmayr_irschik gauss_5_3 tangent, scalar and batched
# on the widest path, in ns and cycles (benchmarks/README.md, "Bimodal kernel timings").
#   bash benchmarks/machine_drift.sh [build/benchmarks/ancf_benchmarks] [samples] [interval]
set -euo pipefail
bench=${1:-build/benchmarks/ancf_benchmarks}
samples=${2:-20}
interval=${3:-60}
isa=$("$bench" --benchmark_list_tests | grep -o 'BM_batch_[a-z0-9]*_gerstmayr_irschik_gauss_5_3_straight/EnergyForceStiffness' | tail -1)
filter="BM_machine_clock|^BM_gerstmayr_irschik_gauss_5_3_straight/EnergyForceStiffness|$isa"
echo "time load clock_GHz scalar_ns scalar_cycles batched_ns_per_element batched_cycles"
for k in $(seq "$samples"); do
  load=$(cut -d' ' -f1 /proc/loadavg)
  "$bench" --benchmark_filter="$filter" --benchmark_min_time=0.2 --benchmark_format=json 2>/dev/null |
    python3 -c '
import json, sys, time
rows = {r["name"]: r for r in json.load(sys.stdin)["benchmarks"]}
clock = next(r for n, r in rows.items() if "machine_clock" in n)
scalar = next(r for n, r in rows.items() if n.startswith("BM_gerstmayr"))
batch = next(r for n, r in rows.items() if n.startswith("BM_batch"))
print(time.strftime("%H:%M:%S"), sys.argv[1], "%.2f" % float(clock["GHz"]), "%.1f" % float(scalar["cpu_time"]),
      "%.0f" % float(scalar["cycles"]), "%.1f" % (float(batch["per_element"]) * 1e9), "%.0f" % float(batch["cycles"]))
' "$load"
  [ "$k" -lt "$samples" ] && sleep "$interval"
done

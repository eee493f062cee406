#!/usr/bin/env bash
# How long a suite takes as a Slurm job array against one local run of it, side by side on this
# machine: a one-node cluster (scripts/slurm/local_cluster.sh) with the machine's CPUs, the suite
# run once locally (`rsim eval --jobs 1`) and once as `rsim submit slurm --shards N --jobs 1`
# (submit to the merge job's end), alternating, REPEATS times; medians, and whether each merge
# equals the local run (timings aside, as tests/eval/slurm_test.cc compares them).
#
#   scripts/slurm/time_array.sh [--skill S] [--suite X] [--shards N] [--repeats R] [--json F]
#
# Needs the built rsim (scripts/setup.sh) and Debian's Slurm and munge packages (setup installs
# them), and python3 for the comparison and the medians (a measurement script, not CI).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
skill=scripted-aloha-transfer-cube
suite=rsim_aloha_transfer_cube
shards=4
repeats=3
json=""
while [ $# -gt 0 ]; do
  case "$1" in
    --skill) skill=$2; shift 2 ;;
    --suite) suite=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --json) json=$2; shift 2 ;;
    *) echo "usage: $0 [--skill S] [--suite X] [--shards N] [--repeats R] [--json F]" >&2; exit 2 ;;
  esac
done
rsim=$root/build/eval/rsim
work=$(mktemp -d /tmp/rsim_time_array.XXXXXX)
cluster=$work/cluster
trap 'bash "$root/scripts/slurm/local_cluster.sh" stop "$cluster"; rm -rf "$work"' EXIT
exports=$(bash scripts/slurm/local_cluster.sh start "$cluster")
eval "$exports"

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }'; }
wait_for_job() {  # until slurmctld reports the job ended (at most 30 min)
  for _ in $(seq 1 18000); do
    state=$(scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
    case "$state" in PENDING|RUNNING|CONFIGURING|COMPLETING|"") sleep 0.1 ;; *) echo "$state"; return ;; esac
  done
  echo TIMEOUT
}

single=(); array=(); equal=()
for r in $(seq 1 "$repeats"); do
  start=$(now)
  "$rsim" eval --skill "$skill" --suite "$suite" --jobs 1 --out "$work/single-$r" >/dev/null 2>&1
  single+=("$(since "$start")")
  start=$(now)
  "$rsim" submit slurm --skill "$skill" --suite "$suite" --shards "$shards" --jobs 1 \
    --out "$work/array-$r" >/dev/null
  merge_job=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["merge_job"])' \
    "$work/array-$r/slurm/jobs.json")
  state=$(wait_for_job "$merge_job")
  array+=("$(since "$start")")
  [ "$state" = COMPLETED ] || { echo "time_array: merge job $merge_job ended $state" >&2; exit 1; }
  equal+=("$(python3 - "$work/single-$r/result.json" "$work/array-$r/merged.json" <<'PY'
import json, sys
def strip(j):
    for e in j["episodes"]:
        e.pop("timings_ms", None); e.pop("budget_violations", None)
    for k in ("provenance", "latency"): j.pop(k, None)
    for k in ("step_ms", "budget_violations", "wall_s", "episodes_per_s"): j["summary"].pop(k, None)
    for t in j["summary"]["per_task"].values():
        t.pop("step_ms", None); t.pop("budget_violations", None)
    for k in ("jobs", "merged_from_shards"): j["protocol"].pop(k, None)
    return j
a, b = (strip(json.load(open(f))) for f in sys.argv[1:])
print("true" if a == b else "false")
PY
)")
  echo "round $r: single ${single[-1]} s, $shards-shard array ${array[-1]} s, equal ${equal[-1]}"
done

python3 - "$json" "$skill" "$suite" "$shards" "$(nproc)" "${single[*]}" "${array[*]}" "${equal[*]}" <<'PY'
import json, platform, statistics, subprocess, sys
out, skill, suite, shards, cpus, single, array, equal = sys.argv[1:]
single = [float(x) for x in single.split()]
array = [float(x) for x in array.split()]
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
record = {
    "what": "a suite as a Slurm job array (submit to merged) against one local rsim eval --jobs 1",
    "command": f"scripts/slurm/time_array.sh --skill {skill} --suite {suite} --shards {shards} --repeats {len(single)}",
    "machine": {"cpu": cpu, "cpus": int(cpus), "slurm": subprocess.run(["sinfo", "-V"], capture_output=True, text=True).stdout.strip()},
    "skill": skill, "suite": suite, "shards": int(shards),
    "single_s": single, "array_s": array,
    "single_median_s": statistics.median(single), "array_median_s": statistics.median(array),
    "array_over_single": statistics.median(array) / statistics.median(single),
    "merged_equals_single": [e == "true" for e in equal.split()],
}
print(json.dumps(record, indent=2))
if out:
    with open(out, "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
PY

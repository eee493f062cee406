#!/usr/bin/env bash
# SIGINT partial results against the run-result schema, checked by ajv (independent of rsim):
# `rsim run --json` and `rsim eval` are interrupted mid-run; each must exit 130 and leave a
# result marked "partial": true that validates.
# usage: partial_schema_check.sh RSIM NODE CHECK_MJS SCHEMA
set -euo pipefail
rsim=$1 node=$2 check=$3 schema=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

interrupt() {  # interrupt SECONDS CMD...: run CMD, SIGINT it after SECONDS, print its exit code
  local seconds=$1
  shift
  "$@" >"$tmp/log" 2>&1 &
  local pid=$!
  sleep "$seconds"
  kill -INT "$pid"
  local code=0
  wait "$pid" || code=$?
  echo "$code"
}

code=$(interrupt 2 env RSIM_FAULT_SLOW_MS=1 "$rsim" run --skill scripted-aloha-transfer-cube \
  --policy slow --episodes 200 --json "$tmp/run.json")
[ "$code" = 130 ] || { cat "$tmp/log"; echo "rsim run: exit $code after SIGINT, expected 130"; exit 1; }
code=$(interrupt 3 "$rsim" eval --skill scripted-aloha-transfer-cube --suite rsim_aloha_transfer_cube \
  --policy slow --episodes 200 --out "$tmp/eval")
[ "$code" = 130 ] || { cat "$tmp/log"; echo "rsim eval: exit $code after SIGINT, expected 130"; exit 1; }
for f in "$tmp/run.json" "$tmp/eval/result.json"; do
  grep -q '"partial": true' "$f" || { echo "$f is not marked partial"; exit 1; }
done
"$node" "$check" "$schema" "$tmp/run.json" "$tmp/eval/result.json"

#!/usr/bin/env bash
# A sweep split into shards run by GNU parallel, then combined with `bench merge`, holds exactly
# the runs of the same sweep run in one process: same row count and the same
# (env, objects, method, run, seed, solved) rows. A work limit instead of a time limit makes both
# deterministic. Exits 77 (ctest: skipped) when GNU parallel is not installed (Debian: parallel).
# Usage: shard_parallel_test.sh REARRANGE_CLI
set -euo pipefail
cli="$(realpath "$1")"
if ! command -v parallel >/dev/null; then
  echo "GNU parallel not installed (Debian package parallel): skipped"
  exit 77
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

sweep=(bench --env planar --objects 2,4 --methods fmrs,birrt-fmrs --runs 3 --seed 1
       --time-limit 0 --work-limit 300 --no-plots)
# --will-cite: GNU parallel otherwise asks once per user for a citation notice.
parallel --will-cite -j2 "$cli" "${sweep[@]}" --shard {}/3 --out "$tmp/shard{}" ::: 0 1 2 \
  >"$tmp/shards.log" 2>&1 || { cat "$tmp/shards.log"; exit 1; }
"$cli" bench merge --out "$tmp/merged" "$tmp/shard0" "$tmp/shard1" "$tmp/shard2" >/dev/null
"$cli" "${sweep[@]}" --out "$tmp/whole" >/dev/null 2>&1

# The compared columns, looked up by name in the header, in a fixed order and sorted.
runs_of() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
           { print $col["env"], $col["objects"], $col["method"], $col["run"], $col["seed"],
                   $col["solved"] }' "$1/runs.csv" | sort
}
runs_of "$tmp/merged" >"$tmp/merged.rows"
runs_of "$tmp/whole" >"$tmp/whole.rows"
expected=$((2 * 2 * 3))  # k values x methods x runs
for rows in merged whole; do
  count=$(wc -l <"$tmp/$rows.rows")
  if [ "$count" -ne "$expected" ]; then
    echo "FAIL: $rows runs.csv has $count runs, expected $expected"
    exit 1
  fi
done
if ! diff -u "$tmp/whole.rows" "$tmp/merged.rows"; then
  echo "FAIL: the merged shards differ from the unsharded sweep (- unsharded, + merged)"
  exit 1
fi
echo "shard_parallel: 3 shards merged into the $expected runs of the unsharded sweep"

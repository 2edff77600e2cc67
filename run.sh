#!/bin/bash
# usage: run.sh label cmd...
l=$1; shift
start=$(date +%s.%N)
timeout 40 "$@" >/tmp/s28/probe2/work/out.txt 2>/tmp/s28/probe2/work/err.txt; rc=$?
t=$(echo "$(date +%s.%N) - $start" | bc)
echo "== $l rc=$rc t=${t:0:5}"; head -c 600 /tmp/s28/probe2/work/err.txt | cat -v; head -c 300 /tmp/s28/probe2/work/out.txt | cat -v
echo "$l rc=$rc" >> /tmp/s28/probe2/work/log.txt

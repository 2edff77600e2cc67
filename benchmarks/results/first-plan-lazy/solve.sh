#!/bin/sh
# usage: solve.sh BINARY TAG -- the first plan on a new scene, from an empty cache
d=/tmp/ab/solve-$2; rm -rf $d
exec $1 solve /work/main/data/problems/grid_tabletop_4.json --method birrt-fmrs --cache-dir $d --out /tmp/ab/solve-$2.plan.json >/tmp/ab/solvelog-$2 2>&1

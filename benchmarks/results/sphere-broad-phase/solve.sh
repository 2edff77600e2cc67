#!/bin/sh
# The first plan on a new scene: grid_tabletop_4 with birrt-fmrs from an empty cache.
# $1: the rearrange binary, $2: a cache folder (emptied first). Run from the repository root.
rm -rf "$2" && exec "$1" solve data/problems/grid_tabletop_4.json --method birrt-fmrs --cache-dir "$2"

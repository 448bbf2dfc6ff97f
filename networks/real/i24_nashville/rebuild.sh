#!/usr/bin/env bash
# Rebuild i24_nashville.net.xml and i24_nashville.rou.xml from Flow's I-24 template.
#
# usage: ./rebuild.sh SRC_DIR
#   SRC_DIR must contain i24_trim.net.xml, taken unchanged from the Flow project
#   (https://github.com/flow-project/flow, commit 01be99c13099bdf45357edf4362b58d8f2cc0de5
#   "i-24 code", head of pull request #988; the same file is in commit
#   572d6c416e8c8fa3a7522f96e1b83418cf960ad1; path examples/exp_configs/templates/sumo/i24_trim.net.xml), e.g.
#     git -C flow fetch origin pull/988/head
#     git -C flow show 01be99c13099bdf45357edf4362b58d8f2cc0de5:examples/exp_configs/templates/sumo/i24_trim.net.xml > SRC_DIR/i24_trim.net.xml
# Needs SUMO's netconvert and duarouter on PATH (checked with SUMO 1.28.0).
set -euo pipefail

if [ $# -ne 1 ]; then
    echo "usage: $0 SRC_DIR (directory holding Flow's i24_trim.net.xml)" >&2
    exit 2
fi
HERE="$(cd "$(dirname "$0")" && pwd)"
SRC="$(cd "$1" && pwd)"
NAME=i24_nashville
SRC_SHA256=0d000987fa37dfd632e7bbda15eb3085734f1c949bece184b30ffe291cb3b126

for tool in netconvert duarouter; do
    command -v "$tool" >/dev/null || { echo "$tool not found on PATH" >&2; exit 1; }
done
[ -f "$SRC/i24_trim.net.xml" ] || { echo "$SRC/i24_trim.net.xml not found" >&2; exit 1; }
if command -v sha256sum >/dev/null; then
    got="$(sha256sum "$SRC/i24_trim.net.xml" | cut -d' ' -f1)"
    [ "$got" = "$SRC_SHA256" ] || echo "warning: i24_trim.net.xml differs from the file this network was cut from (sha256 $got)" >&2
fi

# Work in a scratch directory with relative file names, so that the headers netconvert and
# duarouter write into their outputs hold no local paths.
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
cp "$SRC/i24_trim.net.xml" "$HERE/$NAME.split.edg.xml" "$HERE/$NAME.ramp.con.xml" "$HERE/$NAME.flows.xml" "$WORK/"
cd "$WORK"

# 1. split the long approach edge 635462234 1400 m from its start
netconvert --sumo-net-file i24_trim.net.xml --edge-files "$NAME.split.edg.xml" \
    --offset.disable-normalization --output-file step1_split.net.xml

# 2. keep the mainline from 690 m upstream of the first off-ramp to the end of 173720363#2, the
#    diamond interchange (both off-ramp branches, the on-ramp with its free right-turn slip, the
#    cross street through its two signals) and the second off-ramp; let netconvert add an
#    acceleration lane at the on-ramp merge (the source has none: the ramp joined lane 0 directly
#    and, under priority rules, never found a gap) and the deceleration lane it pairs with at the
#    second off-ramp.
MAINLINE="635462234,173720363#0,173720363#1,173720363#2"
RAMPS="19591000#0,19591000#1,19591003,180933392#0,180933392#1,173720376,41888573"
CROSS="240000838#40,-240000838#40,246744934#0,-246744934#0,246744934#1,-246744934#1,246744934#2,-246744934#2,635462233,-635462233"
netconvert --sumo-net-file step1_split.net.xml \
    --keep-edges.explicit "$MAINLINE,$RAMPS,$CROSS" \
    --ramps.set 173720363#1 \
    --offset.disable-normalization --output-file step2_cut.net.xml

# 3. fix the lane connections at the added acceleration and deceleration lanes (see $NAME.ramp.con.xml)
netconvert --sumo-net-file step2_cut.net.xml --connection-files "$NAME.ramp.con.xml" \
    --offset.disable-normalization --output-file "$NAME.net.xml"

duarouter --net-file "$NAME.net.xml" --route-files "$NAME.flows.xml" \
    --keep-flows --seed 42 --no-step-log \
    --output-file "$NAME.rou.xml"

cp "$NAME.net.xml" "$NAME.rou.xml" "$HERE/"
echo "rebuilt $HERE/$NAME.net.xml and $HERE/$NAME.rou.xml"

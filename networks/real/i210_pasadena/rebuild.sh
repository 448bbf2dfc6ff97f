#!/usr/bin/env bash
# Rebuild i210_pasadena.net.xml and i210_pasadena.rou.xml from Flow's I-210 template.
#
# usage: ./rebuild.sh SRC_DIR
#   SRC_DIR must contain test2.net.xml, taken unchanged from the Flow project
#   (https://github.com/flow-project/flow, commit a511c41c48e6b928bb2060de8ad1ef3c3e3d9554,
#   path examples/exp_configs/templates/sumo/test2.net.xml), e.g.
#     git -C flow show a511c41c48e6b928bb2060de8ad1ef3c3e3d9554:examples/exp_configs/templates/sumo/test2.net.xml > SRC_DIR/test2.net.xml
# Needs SUMO's netconvert and duarouter on PATH (checked with SUMO 1.28.0).
set -euo pipefail

if [ $# -ne 1 ]; then
    echo "usage: $0 SRC_DIR (directory holding Flow's test2.net.xml)" >&2
    exit 2
fi
HERE="$(cd "$(dirname "$0")" && pwd)"
SRC="$(cd "$1" && pwd)"
NAME=i210_pasadena
SRC_SHA256=cf3d3d43e85a840cf5d2a96e2a9ca4fc349832ef650a8a83067787a1912853de

for tool in netconvert duarouter; do
    command -v "$tool" >/dev/null || { echo "$tool not found on PATH" >&2; exit 1; }
done
[ -f "$SRC/test2.net.xml" ] || { echo "$SRC/test2.net.xml not found" >&2; exit 1; }
if command -v sha256sum >/dev/null; then
    got="$(sha256sum "$SRC/test2.net.xml" | cut -d' ' -f1)"
    [ "$got" = "$SRC_SHA256" ] || echo "warning: test2.net.xml differs from the file this network was cut from (sha256 $got)" >&2
fi

# Work in a scratch directory with relative file names, so that the headers netconvert and
# duarouter write into their outputs hold no local paths.
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
cp "$SRC/test2.net.xml" "$HERE/$NAME.fix.nod.xml" "$HERE/$NAME.flows.xml" "$WORK/"
cd "$WORK"

# Edges kept: the Ventura Freeway mainline, the two merging on-ramps (Colorado Freeway
# connector and the metered ramp), the San Rafael Avenue off-ramp with its signalised terminal,
# the short on-ramp from that terminal, and a few stubs of San Rafael Avenue on either side.
MAINLINE="119257914,119257908#0,119257908#1-AddedOnRampEdge,119257908#1,119257908#1-AddedOffRampEdge,119257908#2,119257908#3"
ONRAMPS="27414342#0,27414342#1-AddedOnRampEdge,27414342#1,27414400,156415534,27414345,299391172#0,299391172#1"
OFFRAMP="173381935,406492897#0,406492897#1"
ARTERIAL="173381921,-173381921,406492896,-406492896,405551582,-405551582,405551583,-405551583,173365377,-173365377,405551584,-405551584"

netconvert --sumo-net-file test2.net.xml \
    --node-files "$NAME.fix.nod.xml" \
    --keep-edges.explicit "$MAINLINE,$ONRAMPS,$OFFRAMP,$ARTERIAL" \
    --offset.disable-normalization \
    --output-file "$NAME.net.xml"

duarouter --net-file "$NAME.net.xml" --route-files "$NAME.flows.xml" \
    --keep-flows --seed 42 --no-step-log \
    --output-file "$NAME.rou.xml"

cp "$NAME.net.xml" "$NAME.rou.xml" "$HERE/"
echo "rebuilt $HERE/$NAME.net.xml and $HERE/$NAME.rou.xml"

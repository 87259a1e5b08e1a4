#!/usr/bin/env bash
# `make demo`: the sample mission with 3 robots on a private master, about half a minute,
# printing the team's decisions as they happen; the run is recorded into a bag.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
OUT="${DEMO_OUT:-$ROOT/.build/demo}"
ROBOTS="${ROBOTS:-3}"
SCALE="${TIME_SCALE:-5}"
mkdir -p "$OUT"
rm -f "$OUT/sample.bag" "$OUT/result.txt"
PORT="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
echo "bite demo: the sample mission with $ROBOTS robots at time scale $SCALE (private master on port $PORT)"
roslaunch -p "$PORT" --no-summary bite sample.launch robots:="$ROBOTS" time_scale:="$SCALE" \
  record:=true bag:="$OUT/sample.bag" result:="$OUT/result.txt" 2>&1 |
  grep --line-buffered -E "decided|halt |failure|gone|mission |problem|ERROR|FATAL|RLException"
verdict="$(head -1 "$OUT/result.txt" 2>/dev/null || echo FAILED)"
echo "bite demo: bag $OUT/sample.bag"
if [ -x "$ROOT/scripts/bite_report" ] && [ -f "$OUT/sample.bag" ]; then
  python3 "$ROOT/scripts/bite_report" "$OUT/sample.bag" -o "$OUT/report.html" >/dev/null &&
    echo "bite demo: report $OUT/report.html"
fi
[ "$verdict" = OK ]

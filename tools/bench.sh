#!/usr/bin/env bash
# `make bench`: the benchmarks on real ROS; writes bench/RESULTS.md and bench/results.json.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
python3 "$ROOT/bench/bench.py" all "$@"

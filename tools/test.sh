#!/usr/bin/env bash
# `make test`: the unit tests (pytest, pure core and simulation), the tools' tests and
# every rostest file, then one closing line `N passed, N failed` covering them all;
# non-zero exit on any failure.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
OUT="$ROOT/.build/test-results"
rm -rf "$OUT" && mkdir -p "$OUT"
passed=0
failed=0

# 1. Unit tests: the pure core and simulation on two workers (pytest-xdist: they share
#    nothing), then the tests of the tools that need the workspace, one at a time (they
#    start masters and processes and time them). BITE_LONG=1 adds the long sweeps.
count() {   # a junit file -> "passed failed"
  python3 - "$1" <<'PY'
import sys, xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except Exception:
    print("0 1"); sys.exit()
suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
tests = sum(int(s.get("tests", 0)) for s in suites)
bad = sum(int(s.get("failures", 0)) + int(s.get("errors", 0)) for s in suites)
skipped = sum(int(s.get("skipped", 0)) for s in suites)
print(tests - bad - skipped, bad if tests else 1)
PY
}
workers="$(nproc)"; [ "$workers" -gt 4 ] && workers=4
python3 -m pytest -q -p no:cacheprovider -n "$workers" "$ROOT/test/unit" \
  --junitxml="$OUT/unit.xml" ${PYTEST_ARGS:-}
python3 -m pytest -q -p no:cacheprovider "$ROOT/test/ros" \
  --junitxml="$OUT/ros.xml" ${PYTEST_ARGS:-}
# 2. The pure tests on Python 3.8 and the newest Python here, and the static check that
#    every module of src/, scripts/ and the unit tests runs on 3.8 (vermin).
bash "$ROOT/tools/pythons.sh" "$OUT"
for file in "$OUT/unit.xml" "$OUT/ros.xml" "$OUT"/python*.xml; do
  [ "$file" = "$OUT/python*.xml" ] && continue   # no other Python here (said above)
  counts="$(count "$file")"
  passed=$((passed + ${counts% *}))
  failed=$((failed + ${counts#* }))
done
if vermin -t=3.8- --no-tips --violations --eval-annotations "$ROOT/src" "$ROOT"/scripts/bite_* \
     "$ROOT/scripts/mission_result.py" "$ROOT/test/unit" >"$OUT/vermin.log" 2>&1; then
  echo "vermin: every module runs on Python 3.8"
  passed=$((passed + 1))
else
  echo "vermin FAILED: a module needs a Python newer than 3.8 (log: $OUT/vermin.log)"
  grep -E "requires|Minimum" "$OUT/vermin.log" | head -10
  failed=$((failed + 1))
fi

# 3. rostest files, each with its own master (rostest starts one on a free port).
for test in "$ROOT"/test/rostest/*.test; do
  [ -n "${ROSTEST_ONLY:-}" ] && [[ "$(basename "$test")" != ${ROSTEST_ONLY} ]] && continue
  name="$(basename "$test" .test)"
  log="$OUT/rostest-$name.log"
  echo "rostest $name ..."
  rostest --text bite "$(basename "$test")" >"$log" 2>&1
  code=$?
  tests="$(grep -m1 -oP '^ \* TESTS: \K[0-9]+' "$log" || echo 0)"
  errors="$(grep -m1 -oP '^ \* ERRORS: \K[0-9]+' "$log" || echo 0)"
  failures="$(grep -m1 -oP '^ \* FAILURES: \K[0-9]+' "$log" || echo 0)"
  bad=$((errors + failures))
  if [ "$code" != 0 ] && [ "$bad" = 0 ]; then bad=1; fi
  if [ "$tests" = 0 ] && [ "$bad" = 0 ]; then bad=1; fi
  good=$((tests - errors - failures)); [ "$good" -lt 0 ] && good=0
  passed=$((passed + good))
  failed=$((failed + bad))
  if [ "$bad" != 0 ]; then
    echo "rostest $name FAILED (log: $log)"
    grep -E "FAIL|Error|error:|AssertionError|problem" "$log" | head -20
  else
    echo "rostest $name: $tests passed"
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" = 0 ]

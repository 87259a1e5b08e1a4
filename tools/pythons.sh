#!/usr/bin/env bash
# The pure tests (engine, simulation, plan, knowledge) on the other Pythons ROS 1 users run:
# 3.8 (ROS Noetic on Ubuntu 20.04) and the newest 3.x this machine has (ROS-O builds use
# 3.12 and 3.13). Each gets a venv of its own in .build/py/<version> with pytest, xdist,
# hypothesis and greenlet from PyPI; an interpreter that is not here is said in one line.
# Writes one junit file per interpreter into $1 (make test counts them).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$1"
PURE=(test_engine.py test_plan.py test_knowledge.py test_knowledge_exchange.py
      test_kbfeed.py test_protocols.py test_barriernames.py test_barrierbook.py
      test_stories.py test_sim_sample.py test_rules.py test_rule_teammate.py
      test_state.py test_explore.py test_action_order.py)

say() { echo "bite test: $*"; }

find_python() {   # a minor version (3.8) -> the path of a working interpreter, or nothing
  local minor="$1" candidate
  for candidate in "$(command -v "python$minor" 2>/dev/null)" \
                   "${PYENV_ROOT:-$HOME/.pyenv}"/versions/"$minor".*/bin/python"$minor"; do
    [ -n "$candidate" ] && [ -x "$candidate" ] && "$candidate" -c "" 2>/dev/null &&
      { echo "$candidate"; return; }
  done
}

newest_minor() {  # the newest 3.x above the system's 3.11 that is here
  local minor
  for minor in 3.15 3.14 3.13 3.12; do
    [ -n "$(find_python "$minor")" ] && { echo "$minor"; return; }
  done
}

venv_for() {      # an interpreter -> a venv with the test tools, made once
  local python="$1" minor="$2" venv="$ROOT/.build/py/$2"
  if ! "$venv/bin/python" -c "import pytest, xdist, hypothesis, greenlet" 2>/dev/null; then
    say "making $venv for the pure tests on Python $minor" >&2
    rm -rf "$venv"
    "$python" -m venv "$venv" &&
      "$venv/bin/pip" install -q --disable-pip-version-check pytest pytest-xdist hypothesis \
        greenlet 2>&1 | grep -v "^WARNING: Location" >&2
  fi
  "$venv/bin/python" -c "import pytest, xdist, hypothesis, greenlet" 2>/dev/null && echo "$venv"
}

minors=(3.8)
newest="$(newest_minor)"
if [ -n "$newest" ]; then minors+=("$newest"); else
  say "no Python newer than 3.11 here (pyenv install 3.13, say): the pure tests ran on 3.8 and 3.11 only"
fi
for minor in "${minors[@]}"; do
  python="$(find_python "$minor")"
  if [ -z "$python" ]; then
    say "Python $minor is not here (pyenv install $minor, say): its pure tests were not run"
    continue
  fi
  venv="$(venv_for "$python" "$minor")"
  if [ -z "$venv" ]; then
    say "could not make a venv with pytest for Python $minor: its pure tests count as failed"
    printf '<testsuite tests="1" failures="1"/>\n' >"$OUT/python$minor.xml"
    continue
  fi
  echo "pure tests on Python $minor ..."
  (cd "$ROOT/test/unit" && "$venv/bin/python" -m pytest -q -p no:cacheprovider -n 2 \
     "${PURE[@]}" --junitxml="$OUT/python$minor.xml" | tail -n 1)
done

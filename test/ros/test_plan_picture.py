"""bite_check --png draws the plan with Graphviz (installed by make's setup)."""
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.mark.skipif(shutil.which("dot") is None, reason="needs Graphviz")
def test_plan_png(tmp_path):
    png = tmp_path / "plan.png"
    done = subprocess.run([sys.executable, f"{ROOT}/scripts/bite_check",
                           f"{ROOT}/plan.xml", "--png", str(png)], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000

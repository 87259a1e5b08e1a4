"""`catkin_make run_tests` runs every rostest file (before, CMakeLists.txt registered one
of 18), and one of them, a test of a user-style package in test/packages, passes that
way: the devel space's env hook lets rostest find the package."""
import glob
import os
import subprocess

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
WS = os.path.join(ROOT, ".build", "ws")


def test_every_rostest_file_has_a_catkin_run_tests_target():
    targets = subprocess.run(["make", "-C", os.path.join(WS, "build"), "help"],
                             capture_output=True, text=True, timeout=120).stdout
    files = sorted(glob.glob(os.path.join(ROOT, "test", "rostest", "*.test")))
    assert len(files) >= 18
    missing = [os.path.basename(f) for f in files
               if f"run_tests_bite_rostest_test_rostest_{os.path.basename(f)}" not in targets]
    assert missing == []


def test_a_rostest_of_a_test_package_passes_through_catkin_make(tmp_path):
    name = "legacy_3.test"     # $(find bite_legacy): test/packages through the env hook
    result = os.path.join(WS, "build", "test_results", "bite",
                          f"rostest-test_rostest_{name.replace('.test', '')}.xml")
    if os.path.exists(result):
        os.remove(result)
    run = subprocess.run(["catkin_make", "-C", WS, f"run_tests_bite_rostest_test_rostest_{name}"],
                         cwd=WS, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:]
    with open(result, encoding="utf-8") as handle:
        xml = handle.read()
    assert 'failures="0"' in xml and 'errors="0"' in xml and 'tests="1"' in xml, xml

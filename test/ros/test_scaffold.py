"""bite_create_pkg: the new package builds with catkin_make and its mission halts."""
import os
import subprocess

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


def sh(command, cwd, timeout=600):
    return subprocess.run(["bash", "-c", command], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


def test_scaffolded_package_builds_and_its_two_robot_mission_halts(tmp_path):
    ws = tmp_path / "ws"
    (ws / "src").mkdir(parents=True)
    made = sh(f"python3 {ROOT}/scripts/bite_create_pkg patrol_demo {ws}/src --robots 2",
              ROOT)
    assert made.returncode == 0, made.stderr
    package = ws / "src" / "patrol_demo"
    for path in ("package.xml", "CMakeLists.txt", "plan.xml", "dependencies.xml",
                 "src/BehaviorBase.py", "src/BehaviorLauncher.py", "src/scan.py",
                 "launch/team.launch", "test/mission.test"):
        assert (package / path).exists(), path
    assert '"Scan": "scan:Scan"' in (package / "src/BehaviorLauncher.py").read_text()
    assert os.access(package / "src/BehaviorLauncher.py", os.X_OK)
    check = sh(f"python3 {ROOT}/scripts/bite_check {package}/plan.xml", ROOT)
    assert check.returncode == 0, check.stdout
    build = sh("catkin_make -DPYTHON_EXECUTABLE=$(command -v python3) > build.log 2>&1 "
               "|| (tail -30 build.log; exit 1)", ws)
    assert build.returncode == 0, build.stdout + build.stderr
    # the commands bite_create_pkg prints, as it prints them (no --text: rostest then reads
    # the test node's junit file, as catkin does)
    advice = made.stdout.splitlines()
    assert "  rostest patrol_demo mission.test" in advice, made.stdout
    run = sh(f"source {ws}/devel/setup.bash && rostest patrol_demo mission.test",
             ws, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:]
    assert "* TESTS: 1" in run.stdout and "* FAILURES: 0" in run.stdout, run.stdout[-3000:]
    assert "did not generate test results" not in run.stdout
    catkin = sh("source devel/setup.bash && catkin_make run_tests > run_tests.log 2>&1 && "
                "catkin_test_results", ws, timeout=400)
    assert catkin.returncode == 0, catkin.stdout[-3000:]
    # rostest's own summary and the test node's junit file, both passed
    assert "Summary: 2 tests, 0 errors, 0 failures" in catkin.stdout, catkin.stdout
    assert (ws / "build/test_results/patrol_demo/rosunit-mission_halts.xml").exists()
    # a failed mission: rostest fails and says why on one line
    verdict = tmp_path / "failed.result"
    verdict.write_text("FAILED\nrobot2 never halted (last: patrol)\n")
    (package / "test" / "verdict.test").write_text(f"""<launch>
  <test test-name="mission_halts" pkg="bite" type="mission_result.py" args="{verdict}"/>
</launch>
""")
    failed = sh(f"source {ws}/devel/setup.bash && rostest patrol_demo verdict.test", ws,
                timeout=120)
    assert failed.returncode != 0
    assert "* FAILURES: 1" in failed.stdout, failed.stdout[-3000:]
    assert "mission FAILED; robot2 never halted (last: patrol)" in failed.stdout, \
        failed.stdout[-3000:]
    again = sh(f"python3 {ROOT}/scripts/bite_create_pkg patrol_demo {ws}/src", ROOT)
    assert again.returncode == 2 and "already exists" in again.stderr


"""bite from an install space, as a ROS user gets it: a catkin workspace of its own in a
temporary folder, `catkin_make install` (and `catkin build` with an install space), then every tool through `rosrun` from
install/setup.bash alone (no source tree, no devel space on any path), and the sample
mission through roslaunch. Before, bite_create_pkg and bite_port looked for the launcher
beside the installed Python package, bite_sim for plan.xml in lib/python3, and
bite_monitor could not start without rosbags."""
import os
import subprocess

import pytest

from rosprocs import free_port

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
VENV_PYTHON = os.path.join(ROOT, ".build", "venv", "bin", "python3")


def workspace(tmp_path_factory, name):
    """A new workspace whose src/ holds bite alone."""
    ws = tmp_path_factory.mktemp(name)
    package = ws / "src" / "bite"
    package.mkdir(parents=True)
    # one link per entry, as tools/setup.sh does, never .build (another workspace)
    for entry in os.listdir(ROOT):
        if entry not in (".build", ".git"):
            os.symlink(os.path.join(ROOT, entry), package / entry)
    return ws


@pytest.fixture(scope="module", name="install")
def install_fixture(tmp_path_factory):
    """A workspace with bite alone, built and installed: its install folder."""
    ws = workspace(tmp_path_factory, "user_ws")
    build = subprocess.run(
        ["bash", "-c", f"catkin_make install -DPYTHON_EXECUTABLE={VENV_PYTHON} "
                       "-DCATKIN_ENABLE_TESTING=OFF > build.log 2>&1 || "
                       "(tail -40 build.log; exit 1)"],
        cwd=ws, env=_clean_env(), capture_output=True, text=True, timeout=900)
    assert build.returncode == 0, build.stdout + build.stderr
    return ws / "install"


def _clean_env(**extra):
    """What a new shell has before it sources a workspace: no ROS_PACKAGE_PATH,
    PYTHONPATH or CMAKE_PREFIX_PATH of this repository's own workspace. Its python3 is
    the venv's, a Python with rosbags as a user's `pip install rosbags` gives (the venv
    holds no bite)."""
    env = {"PATH": f"{os.path.dirname(VENV_PYTHON)}:/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root"),
           "LANG": "C.UTF-8"}
    env.update(extra)
    return env


def user(install, command, cwd, timeout=300, **env):
    """`command` in a shell that sourced only the install space."""
    return subprocess.run(["bash", "-c", f"source {install}/setup.bash && {command}"],
                          cwd=cwd, env=_clean_env(**env), capture_output=True, text=True,
                          timeout=timeout)


def test_the_tools_find_their_files_in_the_install_space(install, tmp_path):
    found = user(install, "rospack find bite", tmp_path)
    assert found.stdout.strip() == f"{install}/share/bite", found.stdout + found.stderr
    made = user(install, f"rosrun bite bite_create_pkg my_mission {tmp_path}", tmp_path)
    assert made.returncode == 0, made.stdout + made.stderr
    package = tmp_path / "my_mission"
    with open(os.path.join(ROOT, "src", "BehaviorBase.py"), encoding="utf-8") as source:
        assert (package / "src" / "BehaviorBase.py").read_text() == source.read()
    assert '"Scan": "scan:Scan"' in (package / "src" / "BehaviorLauncher.py").read_text()
    check = user(install, f"rosrun bite bite_check {package}/plan.xml", tmp_path)
    assert check.returncode == 0, check.stdout + check.stderr
    ported = user(install, f"rosrun bite bite_port --check {package}", tmp_path)
    assert ported.returncode == 0, ported.stdout + ported.stderr
    assert "0 file(s) to rewrite" in ported.stdout
    sim = user(install, "rosrun bite bite_sim --robots 3 --quiet", tmp_path)
    assert sim.returncode == 0, sim.stdout + sim.stderr
    assert sim.stdout.startswith("OK: 3 robots"), sim.stdout


def test_bite_monitor_starts_without_rosbags_and_says_what_a_bag_needs(install, tmp_path):
    """/usr/bin/python3 has rospy but not rosbags (the venv has it): the live view is
    there, and --bag says in one line what to install."""
    monitor = f"{install}/lib/bite/bite_monitor"
    helped = user(install, f"/usr/bin/python3 {monitor} --help", tmp_path)
    assert helped.returncode == 0 and "--bag" in helped.stdout, helped.stderr
    bag = user(install, f"/usr/bin/python3 {monitor} --bag run.bag", tmp_path)
    assert bag.returncode == 2, bag.stdout + bag.stderr
    assert bag.stderr.strip().count("\n") == 0 and "pip install rosbags" in bag.stderr


def test_the_sample_mission_runs_from_the_install_space_and_its_bag_reports(install,
                                                                           tmp_path):
    """bag:= and result:= relative, as the README writes them: they land in the
    directory roslaunch was started in (before, in ROS_HOME, where roslaunch runs its
    nodes), where bite_report then finds the bag."""
    port = free_port()
    bag, result = tmp_path / "run.bag", tmp_path / "result.txt"
    run = user(install, f"roslaunch -p {port} --no-summary bite sample.launch robots:=2 "
                        "time_scale:=5 record:=true bag:=run.bag result:=result.txt",
               tmp_path, timeout=300, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
               ROS_HOME=str(tmp_path / "ros_home"))
    assert result.read_text().splitlines()[0] == "OK", run.stdout[-3000:]
    assert bag.exists() and not (tmp_path / "ros_home" / "run.bag").exists()
    report = user(install, "rosrun bite bite_report run.bag -o report.html", tmp_path)
    assert report.returncode == 0, report.stdout + report.stderr
    assert "robot2" in (tmp_path / "report.html").read_text()


def test_catkin_build_installs_a_bite_whose_tools_work(tmp_path_factory, tmp_path):
    """catkin_tools' `catkin build`, the other way users build, into an install space."""
    ws = workspace(tmp_path_factory, "catkin_tools_ws")
    build = subprocess.run(
        ["bash", "-c", "catkin init > /dev/null && catkin config --install "
                       f"-DPYTHON_EXECUTABLE={VENV_PYTHON} -DCATKIN_ENABLE_TESTING=OFF "
                       "> /dev/null && catkin build --no-status > build.log 2>&1 || "
                       "(tail -40 build.log; exit 1)"],
        cwd=ws, env=_clean_env(), capture_output=True, text=True, timeout=900)
    assert build.returncode == 0, build.stdout + build.stderr
    install = ws / "install"
    sim = user(install, "rosrun bite bite_sim --robots 3 --quiet", tmp_path)
    assert sim.returncode == 0 and sim.stdout.startswith("OK: 3 robots"), sim.stdout
    made = user(install, f"rosrun bite bite_create_pkg my_mission {tmp_path}", tmp_path)
    assert made.returncode == 0, made.stdout + made.stderr
    assert (tmp_path / "my_mission" / "src" / "BehaviorLauncher.py").exists()


def readme_explore_example():
    """The README's worked bite_explore example: its plan, and its two commands."""
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as handle:
        after = handle.read().split("<!-- explore-example -->", 1)[1]
    plan = after.split("```xml\n", 1)[1].split("```", 1)[0]
    commands = after.split("```bash\n", 1)[1].split("```", 1)[0].strip().splitlines()
    return plan, commands


def test_the_readmes_explore_example_as_typed(install, tmp_path):
    """Saved as track.xml, the plan's finding is liveness from the start; its trace
    replays as a story; with the termination the README suggests, both pass."""
    plan, (explore, replay) = readme_explore_example()
    assert explore.startswith("rosrun bite bite_explore track.xml") and \
        replay == "rosrun bite bite_sim --replay track.trace"
    (tmp_path / "track.xml").write_text(plan)
    found = user(install, explore, tmp_path)
    assert found.returncode == 1, found.stdout + found.stderr
    assert "VIOLATION liveness: robot1 (running track), robot2 (running track) not " \
           "halted" in found.stdout and "0 steps from the start" in found.stdout
    shown = user(install, replay, tmp_path)
    assert shown.returncode == 1, shown.stdout + shown.stderr
    assert "DECISION track" in shown.stdout
    assert shown.stdout.strip().endswith("FAILED: track.trace breaks 'liveness'")
    mended = plan.replace("<preCond>TargetFound</preCond>",
                          "<preCond>TargetFound</preCond>\n"
                          "      <termCond>TargetLost</termCond>")
    (tmp_path / "track.xml").write_text(mended)
    again = user(install, replay, tmp_path)
    assert again.returncode == 0 and again.stdout.strip().endswith(
        "OK: track.trace no longer breaks 'liveness'"), again.stdout + again.stderr
    clean = user(install, explore.replace(" --trace track.trace", ""), tmp_path)
    assert clean.returncode == 0 and clean.stdout.strip().endswith(": 0 violations"), \
        clean.stdout + clean.stderr

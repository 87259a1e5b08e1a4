"""A mission whose behaviour cannot be imported ends by itself and says why.

Three robots run test/packages/bite_broken (its one behaviour imports a module that does
not exist) with the default /bite/on_gave_up (halt) and bite_mission `required`, as the
sample's launch file has it: roslaunch returns by itself, and the verdict names every
robot's behaviour that gave up with the exception.
"""
import subprocess

from rosprocs import free_port

NO_MODULE = "ModuleNotFoundError: No module named 'bite_no_such_module'"
ROBOTS = ("robot1", "robot2", "robot3")


def test_a_mission_whose_behaviours_all_gave_up_ends_by_itself_naming_the_exception(
        tmp_path):
    result = tmp_path / "result"
    robots = "".join(f'''
  <include file="$(find bite)/launch/robot.launch">
    <arg name="package" value="bite_broken"/>
    <arg name="robot" value="{r}"/>
    <arg name="team" value="{','.join(ROBOTS)}"/>
    <arg name="output" value="log"/>
  </include>''' for r in ROBOTS)
    run = tmp_path / "run.launch"
    run.write_text(f'''<launch>
{robots}
  <node name="mission" pkg="bite" type="bite_mission" required="true" output="screen"
        args="--team {','.join(ROBOTS)} --result {result}"/>
</launch>''')
    done = subprocess.run(["roslaunch", "-p", str(free_port()), str(run)],
                          capture_output=True, text=True, timeout=240)
    assert result.exists(), done.stdout[-3000:] + done.stderr[-2000:]
    lines = result.read_text().splitlines()
    assert lines[0] == "FAILED", lines
    gave_up = [line for line in lines if line.startswith("gave up: ")]
    assert sorted(gave_up) == [f"gave up: {r} behaviour Work of 'work': {NO_MODULE}"
                               for r in ROBOTS], lines
    assert "gave up after 2 restarts" in done.stdout and NO_MODULE in done.stdout


def test_the_check_says_so_before_the_mission_is_run():
    """bite_port --check imports the package's behaviours as the launcher would."""
    done = subprocess.run(["rosrun", "bite", "bite_port", "--check",
                           subprocess.check_output(["rospack", "find", "bite_broken"],
                                                   text=True).strip()],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 1, done.stdout
    assert "src/work.py:3: error: behaviour 'Work' (work:Work) cannot be imported: " \
        f"{NO_MODULE}" in done.stdout, done.stdout

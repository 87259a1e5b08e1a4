"""Multi-machine the way the README shows it: one roslaunch, on host a, whose launch file
declares host b as a `<machine>` and names it in robot.launch's `machine` argument for
robots 3 and 4. roslaunch starts them on host b over ssh (Debian's openssh-server inside
host b's network namespace, key-based root login, the host key in known_hosts, an
env-loader that sets host b's ROS_IP and sources the workspace), as it would on a second
computer; the test makes no second roslaunch of its own. The sample mission must end OK
with all four robots, robots 3 and 4 (and their behaviour processes) running on host b."""
import os
import shutil
import subprocess

import pytest

from rosprocs import wait_until
from test_netns import HOSTS, ON_HOST, PORT, ROBOTS, two_hosts, why_not

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
SSHD = "/usr/sbin/sshd"

pytestmark = pytest.mark.skipif(bool(why_not()) or not os.path.exists(SSHD),
                                reason=why_not() or "no sshd (Debian's openssh-server)")


def keys(where):
    """A host key for host b's sshd and a client key for roslaunch, with the files
    each side reads: authorized_keys for sshd, ~/.ssh (id, known_hosts) for paramiko."""
    where.mkdir()
    home = where / "home"
    (home / ".ssh").mkdir(parents=True)
    for key in (where / "host_key", home / ".ssh" / "id_ed25519"):
        subprocess.run(["ssh-keygen", "-q", "-t", "ed25519", "-N", "", "-f", str(key)],
                       check=True, timeout=30)
    (where / "authorized_keys").write_text((home / ".ssh" / "id_ed25519.pub").read_text())
    host_key = (where / "host_key.pub").read_text().split()
    (home / ".ssh" / "known_hosts").write_text(f"{HOSTS['b']} {host_key[0]} {host_key[1]}\n")
    config = where / "sshd_config"
    config.write_text("\n".join([
        f"ListenAddress {HOSTS['b']}", f"HostKey {where}/host_key",
        f"PidFile {where}/sshd.pid", f"AuthorizedKeysFile {where}/authorized_keys",
        "PermitRootLogin prohibit-password", "PasswordAuthentication no",
        "KbdInteractiveAuthentication no", "UsePAM no", "StrictModes no", ""]))
    return home, config


def env_loader(path, home_b):
    """What roslaunch runs on host b before its child: host b's address and ROS_HOME,
    the workspace sourced (ROS_MASTER_URI comes from roslaunch)."""
    path.write_text("\n".join([
        "#!/bin/sh",
        f"export ROS_IP={HOSTS['b']} ROS_HOSTNAME={HOSTS['b']} ROS_HOME={home_b}",
        f"export PATH={ROOT}/.build/venv/bin:/usr/bin:/bin",
        f". {ROOT}/.build/ws/devel/setup.sh",
        'exec "$@"', ""]))
    path.chmod(0o755)
    return path


def launch_file(path, loader, bag, result):
    """The README's way: the machine declared once, named per robot."""
    team = ",".join(ROBOTS)
    parts = ['<launch>',
             f'  <machine name="host_b" address="{HOSTS["b"]}" user="root" '
             f'env-loader="{loader}" timeout="60"/>',
             '  <param name="/bite/seed" value="2"/>',
             '  <param name="/bite/wait_for_listeners" value="2"/>']
    for robot in ROBOTS:
        parts += ['  <include file="$(find bite)/launch/robot.launch">',
                  f'    <arg name="robot" value="{robot}"/>',
                  f'    <arg name="team" value="{team}"/>',
                  '    <arg name="time_scale" value="3"/>', '    <arg name="output" value="log"/>']
        if robot in ON_HOST["b"]:
            parts.append('    <arg name="machine" value="host_b"/>')
        parts.append('  </include>')
    parts += ['  <node name="mission" pkg="bite" type="bite_mission" output="screen" '
              f'required="true" args="--robots 4 --sample --record {bag} --result {result}"/>',
              '</launch>', '']
    path.write_text("\n".join(parts))
    return path


def test_robots_on_another_machine_are_started_by_roslaunch_over_ssh(tmp_path):
    os.makedirs("/run/sshd", exist_ok=True)      # sshd's privilege separation directory
    home, config = keys(tmp_path / "ssh")
    home_a, home_b = tmp_path / "ros_a", tmp_path / "ros_b"
    home_a.mkdir()
    home_b.mkdir()
    bag, result = home_a / "run.bag", home_a / "result"
    loader = env_loader(tmp_path / "env_loader.sh", home_b)
    launch = launch_file(tmp_path / "team.launch", loader, bag, result)
    with two_hosts() as hosts:
        log = open(tmp_path / "launch.log", "w+")
        hosts.run("b", [SSHD, "-D", "-e", "-f", str(config)], home_b, log)
        hosts.run("a", ["roscore", "-p", str(PORT)], home_a, log)
        assert wait_until(lambda: subprocess.run(
            ["ip", "netns", "exec", hosts.ns["a"], "rostopic", "list"],
            env=hosts.env("a", home_a), capture_output=True, timeout=30).returncode == 0,
            30), "the master did not start on host a"
        env = dict(hosts.env("a", home_a), HOME=str(home))    # paramiko reads ~/.ssh
        proc = subprocess.Popen(["ip", "netns", "exec", hosts.ns["a"], "roslaunch",
                                 "--wait", str(launch)], env=env, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
        hosts.procs.append(proc)

        def text():
            log.flush()
            return (tmp_path / "launch.log").read_text()
        assert wait_until(result.exists, 240), f"the mission did not end\n{text()[-4000:]}"
        verdict = result.read_text()
        hosts.stop_all()
    assert verdict.startswith("OK"), verdict + text()[-3000:]
    assert f"remote[{HOSTS['b']}-0]" in text(), "roslaunch started a child on host b"
    ran_on = {}
    for robot in ROBOTS:
        for host, ros_home in (("a", home_a), ("b", home_b)):
            if list(ros_home.glob(f"log/*/{robot}-bite-*.log")):
                ran_on.setdefault(robot, set()).add(host)
    assert ran_on == {"robot1": {"a"}, "robot2": {"a"}, "robot3": {"b"}, "robot4": {"b"}}
    behaviours_b = {p.name.split("-")[0] for p in home_b.glob("log/*/robot*-*.log")
                    if "-bite-" not in p.name}
    assert behaviours_b <= {"robot3", "robot4"} and behaviours_b, \
        "robots 3 and 4 started their behaviour processes on host b"
    shutil.rmtree(tmp_path / "ssh", ignore_errors=True)

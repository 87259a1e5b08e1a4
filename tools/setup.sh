#!/usr/bin/env bash
# Installs what the project needs, once: Debian's ROS 1 packages (unless a ROS with rospy is
# already there), a venv from /usr/bin/python3 with rosbags, and the catkin workspace in
# .build/ws linking this repository. Quiet and quick when nothing is missing.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$ROOT/.build"
VENV="$BUILD/venv"
WS="$BUILD/ws"
APT_PACKAGES=(ros-core-dev python3-rospy python3-roslaunch python3-rostest python3-rosbag
              rosbash catkin catkin-tools catkin-lint ros-message-generation ros-message-runtime
              libstd-msgs-dev python3-std-msgs python3-pytest python3-pytest-xdist python3-hypothesis python3-venv
              python3-greenlet tmux graphviz iproute2 nftables openssh-server python3-geometry-msgs)
# (openssh-server: test_netns_ssh runs its own sshd inside a network namespace;
#  python3-geometry-msgs: the README's first mission drives cmd_vel, test_first_mission)

say() { echo "bite setup: $*"; }

have_ros() {
  command -v catkin_make >/dev/null && command -v rostest >/dev/null &&
    command -v roscore >/dev/null && /usr/bin/python3 -c "import rospy, roslaunch, rosbag" 2>/dev/null
}

missing_debs() {
  local missing=()
  for p in "${APT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  echo "${missing[@]:-}"
}

# 1. ROS 1 and the test tools. On Ubuntu with ROS Noetic sourced, use it as it is.
if [ -n "${ROS_DISTRO:-}" ] && [ "${ROS_DISTRO}" != "Debian" ] && have_ros; then
  :
else
  missing="$(missing_debs)"
  if [ -n "$missing" ]; then
    if [ "$(id -u)" != 0 ]; then
      say "missing Debian packages: $missing; run 'sudo apt-get install $missing' and retry"
      exit 1
    fi
    say "installing Debian packages: $missing"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    # shellcheck disable=SC2086
    apt-get install -y -qq $missing >/dev/null
  fi
fi

# 2. A venv on top of the system Python (rospy stays visible), holding rosbags.
if [ ! -x "$VENV/bin/python3" ]; then
  say "creating $VENV"
  /usr/bin/python3 -m venv --system-site-packages "$VENV"
fi
if ! "$VENV/bin/python3" -c "import rosbags" 2>/dev/null; then
  say "installing rosbags into the venv"
  "$VENV/bin/pip" install -q --disable-pip-version-check 'rosbags>=0.9'
fi
# vermin: make test's static check that the code runs on Python 3.8 (ROS Noetic's)
if [ ! -x "$VENV/bin/vermin" ]; then
  say "installing vermin into the venv"
  "$VENV/bin/pip" install -q --disable-pip-version-check vermin
fi

# 3. The catkin workspace; rebuilt when the build inputs changed. The package folder holds
#    one link per top-level entry of the repository, never one link to the repository
#    itself: that would put .build inside the package and send `rosrun` (find -L) in a loop.
PKG="$WS/src/bite"
[ -L "$PKG" ] && rm -f "$PKG"
mkdir -p "$PKG"
for entry in "$ROOT"/* "$ROOT"/.ci; do
  [ -e "$entry" ] || continue
  name="$(basename "$entry")"
  [ -L "$PKG/$name" ] || ln -sfn "$entry" "$PKG/$name"
done
for link in "$PKG"/*; do
  [ -L "$link" ] && [ ! -e "$link" ] && rm -f "$link"
done
# The user-style packages the tests run (test/packages/*) are found as a user's clone of
# bite finds them: its devel space's env hook puts test/packages on ROS_PACKAGE_PATH.
# Links to them that earlier versions of this script made go.
for link in "$WS"/src/*; do
  [ -L "$link" ] && case "$(readlink "$link")" in "$ROOT"/test/packages/*) rm -f "$link" ;; esac
  [ -L "$link" ] && [ ! -e "$link" ] && rm -f "$link"
done
STAMP="$WS/.built"
newest="$(find "$ROOT/CMakeLists.txt" "$ROOT/package.xml" "$ROOT/setup.py" "$ROOT/msg" \
  "$ROOT/srv" "$ROOT/src" "$ROOT/scripts" "$ROOT/env-hooks" -newer "$STAMP" -print \
  -quit 2>/dev/null || true)"
if [ ! -f "$STAMP" ] || [ ! -f "$WS/devel/setup.bash" ] || [ -n "$newest" ]; then
  say "building the catkin workspace in $WS"
  log="$BUILD/catkin_make.log"
  if ! (cd "$WS" && PATH="$VENV/bin:/usr/bin:$PATH" catkin_make \
        -DPYTHON_EXECUTABLE="$VENV/bin/python3" -DCMAKE_BUILD_TYPE=Release >"$log" 2>&1); then
    tail -40 "$log"
    say "catkin_make failed; the whole log is in $log"
    exit 1
  fi
  touch "$STAMP"
fi

# 4. Bytecode for the package's Python, as an installed package has it. Without it (where
#    PYTHONDONTWRITEBYTECODE is set, or the sources are read-only) every process of every
#    robot compiles bite's modules again at start: 2 to 4 MiB more per process (the
#    compiler's memory stays in the heap) and slower starts. Quick when nothing changed.
"$VENV/bin/python3" -m compileall -q -j 0 "$ROOT/src" "$ROOT/test/packages" \
  "$WS/devel/lib/python3/dist-packages" >/dev/null

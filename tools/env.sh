# Sourced by the make targets: the venv's python3 and /usr/bin first, the workspace sourced,
# ROS logs kept inside .build so runs never write to ~/.ros.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$ROOT/.build/venv/bin:/usr/bin:$PATH"
export ROS_HOME="${ROS_HOME:-$ROOT/.build/ros_home}"
mkdir -p "$ROS_HOME"
# catkin's setup scripts read unset variables: source them without `set -u`
case $- in *u*) _bite_nounset=1; set +u ;; *) _bite_nounset=0 ;; esac
# shellcheck disable=SC1091
source "$ROOT/.build/ws/devel/setup.bash"
[ "$_bite_nounset" = 1 ] && set -u
unset _bite_nounset
export PATH="$ROOT/.build/venv/bin:/usr/bin:$PATH"

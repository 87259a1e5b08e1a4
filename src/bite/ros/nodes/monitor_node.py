"""`bite_monitor`: the live terminal view of a whole team, or a bag replayed."""
from __future__ import annotations

import argparse
import shutil
import sys
import threading
import time
from typing import List, Optional, Set

from bite.runs.bagtrace import NeedsRosbags, entry_text, read_bag
from bite.runs.monitor import TeamView

CLEAR = "\x1b[H\x1b[2J"


def draw(view: TeamView, now: float) -> None:
    width = shutil.get_terminal_size((120, 40)).columns
    sys.stdout.write(CLEAR + "\n".join(view.render(now, width)) + "\n")
    sys.stdout.flush()


def replay(path: str, speed: float, rate: float) -> int:
    try:
        run = read_bag(path)
    except NeedsRosbags as error:
        print(f"bite_monitor --bag: {error}", file=sys.stderr)
        return 2
    except Exception as error:  # noqa: BLE001 - any unreadable bag gets one message
        print(f"bite_monitor: cannot read {path}: {error}", file=sys.stderr)
        return 1
    view = TeamView(start=run.start)
    items = [(s[0], "status", s) for s in run.statuses]
    items += [(e.stamp, "event", e) for e in run.events]
    items += [(m.stamp, "team", m) for m in run.team]
    items.sort(key=lambda i: i[0])
    wall0, next_draw = time.time(), 0.0
    for stamp, kind, item in items:
        while (stamp - run.start) / speed > time.time() - wall0:
            time.sleep(min(1.0 / rate, 0.05))
            if time.time() >= next_draw:
                next_draw = time.time() + 1.0 / rate
                draw(view, run.start + (time.time() - wall0) * speed)
        if kind == "status":
            _s, robot, phase, stack, barrier, waiting, failed = item
            view.status(robot, phase, stack, barrier, waiting, failed)
        elif kind == "event":
            view.event(item.stamp, item.robot, item.kind, item.node, item.team, item.params,
                       item.detail, item.cause)
        else:
            view.heartbeat(item.sender, item.stamp)
            for key, value, origin, _clock in (item.facts if item.kind == "FACT" else ()):
                view.fact(item.stamp, key, value, origin)
    draw(view, run.end)
    return 0


def live(robots: List[str], rate: float, duration: float) -> int:
    import rospy
    from bite.msg import Event, Status, TeamMessage
    from bite.ros.names import ORIGINAL_ROOT
    rospy.init_node("bite_monitor", anonymous=True)
    view = TeamView(start=time.time())
    lock = threading.Lock()
    watched: Set[str] = set()

    def on_status(msg: Status) -> None:
        with lock:
            view.status(msg.robot, msg.phase,
                        [entry_text(e.node, e.team, e.params) for e in msg.stack],
                        msg.barrier, msg.waiting_for, msg.failed)

    def on_event(msg: Event) -> None:
        with lock:
            view.event(msg.stamp.to_sec(), msg.robot, msg.kind, msg.node, msg.team,
                       msg.params, msg.detail, msg.cause)

    def on_team(msg: TeamMessage) -> None:
        with lock:
            view.heartbeat(msg.sender, time.time())
            if msg.kind == "FACT" and not msg.catchup:
                for fact in msg.facts:
                    view.fact(time.time(), fact.key, fact.value, fact.origin)

    subs = [rospy.Subscriber(str(rospy.get_param("/bite/team_topic", "/bite/team")),
                             TeamMessage, on_team, queue_size=1000)]

    def watch(namespace: str) -> None:
        """Follow the robot whose topics are under `namespace` (`/robot1`)."""
        if namespace not in watched:
            watched.add(namespace)
            subs.append(rospy.Subscriber(f"{namespace}/bite/status", Status, on_status))
            subs.append(rospy.Subscriber(f"{namespace}/bite/events", Event, on_event))

    for robot in robots:
        # in its namespace, or in the root namespace under /bite/<robot> (bite.ros.names)
        watch(f"/{robot}")
        watch(f"{ORIGINAL_ROOT}/{robot}")
    end = time.time() + duration if duration else float("inf")
    next_scan = 0.0
    while not rospy.is_shutdown() and time.time() < end:
        if not robots and time.time() >= next_scan:
            next_scan = time.time() + 2.0
            for topic, _type in rospy.get_published_topics():
                if topic.endswith("/bite/status"):
                    watch(topic[:-len("/bite/status")])
        with lock:
            draw(view, time.time())
        time.sleep(1.0 / rate)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_monitor",
                                     description="Live view of a BITE team, or a bag replay.")
    parser.add_argument("--robots", default="", help="robot names, comma-separated "
                        "(default: every robot that publishes bite/status)")
    parser.add_argument("--bag", help="replay this recorded run instead")
    parser.add_argument("--speed", type=float, default=1.0, help="replay speed")
    parser.add_argument("--rate", type=float, default=4.0, help="refreshes per second")
    parser.add_argument("--duration", type=float, default=0.0, help="stop after seconds")
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args([a for a in argv if ":=" not in a])
    if args.bag:
        return replay(args.bag, args.speed, args.rate)
    return live([r for r in args.robots.split(",") if r], args.rate, args.duration)

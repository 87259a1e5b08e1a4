"""A robot's main node tells a master that is gone from one that is only busy: a master
whose port takes connections but which misses its answers (the start of 32 robots on 2
cores) is not lost, so the team does not halt for it; one whose port refuses is lost
after three questions; even a busy one is lost at last (a frozen process)."""
import queue
import socket

import pytest

from bite.ros.link import master_watch
@pytest.fixture
def watch(monkeypatch):
    """A watch that asks fast, of a master that never answers; the test says whether
    its port takes connections."""
    monkeypatch.setattr(master_watch, "PERIOD", 0.01)
    monkeypatch.setattr(master_watch, "knows_node", lambda caller_id: None)
    posts: "queue.Queue" = queue.Queue()

    def start(reachable: bool, busy_lost_after: int = 10**6):
        monkeypatch.setattr(master_watch, "master_refuses", lambda: not reachable)
        monkeypatch.setattr(master_watch, "BUSY_LOST_AFTER", busy_lost_after)
        made = master_watch.MasterWatch("/robot1/bite", posts.put)
        return made, posts
    made = []
    yield lambda *args: made.append(start(*args)) or made[-1]
    for one, _posts in made:
        one.stop()


def test_a_master_whose_port_refuses_is_lost(watch):
    made, posts = watch(False)
    kind, up, _when = posts.get(timeout=10)
    assert (kind, up, made.up) == ("master", False, False)


def test_a_connection_that_times_out_is_no_refusal(monkeypatch):
    """A master's full listen queue (busy with the start of 32 robots) lets connections
    time out: that is not a refusal."""
    monkeypatch.setattr(master_watch, "TIMEOUT", 0.5)
    with socket.socket() as listening:
        listening.bind(("127.0.0.1", 0))
        listening.listen(0)                       # never accepted: the queue fills
        port = listening.getsockname()[1]
        monkeypatch.setattr(master_watch.rosgraph, "get_master_uri",
                            lambda: f"http://127.0.0.1:{port}/")
        held = []
        try:
            while len(held) < 16:
                held.append(socket.create_connection(("127.0.0.1", port), timeout=0.5))
        except OSError:
            pass                                  # the queue is full
        assert held and master_watch._connect() is None   # a connection times out
        assert not master_watch.master_refuses()
        for one in held:
            one.close()
    assert master_watch.master_refuses(), "nothing listens there now"


def test_a_busy_master_is_not_lost(watch):
    made, posts = watch(True)
    with pytest.raises(queue.Empty):
        posts.get(timeout=1.0)       # 100 questions unanswered, none of them a loss
    assert made.up


def test_a_master_that_never_answers_is_lost_at_last(watch):
    made, posts = watch(True, 20)
    kind, up, _when = posts.get(timeout=10)
    assert (kind, up, made.up) == ("master", False, False)

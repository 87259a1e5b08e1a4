"""Shells carry out the cores' actions through one table (bite.team.actions)."""
import typing

import pytest

from bite.team.actions import Action, UnhandledAction, carry_out
from bite.team.messages import Halt, Send, TeamMsg
from bite.sim.simulation import Simulation

from helpers import sample_plan


def test_an_action_without_a_handler_is_an_error_not_silence():
    done = []
    handlers = {Send: lambda context, action: done.append((context, action))}
    send = Send(TeamMsg(sender="r1", kind="HEARTBEAT"))
    carry_out(handlers, [send], "a shell", "ctx")
    assert done == [("ctx", send)]
    with pytest.raises(UnhandledAction, match="a shell has no handler for Halt"):
        carry_out(handlers, [Halt(True, "plan finished")], "a shell", "ctx")


def test_the_simulation_handles_every_action_of_the_cores():
    sim = Simulation(sample_plan(), ["robot1", "robot2"])
    assert set(typing.get_args(Action)) == set(sim._handlers)

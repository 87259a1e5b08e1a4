"""Small helpers shared by the unit tests."""
import os
import textwrap

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
SAMPLE_PLAN = os.path.join(ROOT, "plan.xml")
SAMPLE_DEPS = os.path.join(ROOT, "dependencies.xml")


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).lstrip())
    return str(path)


def sample_plan():
    from bite.plan.model import load_plan
    return load_plan(SAMPLE_PLAN, SAMPLE_DEPS)


def counting_wait_for_information(record):
    """The sample's WaitForInformation that calls record(instance, reports) after each
    EnemyFound it takes in, so a test can see every count it went through.

    `instance` numbers the behaviours in the order they were made. It is not id(): a
    behaviour that ended is freed, and the next one can get its address (a CI run read
    one instance counting 1, 2 and a later one 1..5 as one behaviour counting twice)."""
    import itertools
    from bite.sim.host import sample_behaviors
    made = itertools.count(1)

    class Counting(sample_behaviors()["WaitForInformation"]):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.instance = next(made)

        def onReceive(self, key, value):
            super().onReceive(key, value)
            if key == "EnemyFound":
                record(self.instance, self.reports)
    return Counting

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
    from bite.plan import load_plan
    return load_plan(SAMPLE_PLAN, SAMPLE_DEPS)


def counting_wait_for_information(record):
    """The sample's WaitForInformation that calls record(behaviour, reports) after each
    EnemyFound it takes in, so a test can see every count it went through."""
    from bite.simbehaviors import WaitForInformation

    class Counting(WaitForInformation):
        def on_receive(self, key, value):
            super().on_receive(key, value)
            if key == "EnemyFound":
                record(self, self.reports)
    return Counting

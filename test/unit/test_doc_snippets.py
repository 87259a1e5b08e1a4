"""The XML that README.md and docs/ show, as a user copies it: a plan passes bite_check,
a dependencies.xml reads with its plan, a launch file is well-formed. Before, the README's
plan.xml had edges to nodes it never declared and failed bite_check as copied."""
import glob
import os
import re
import xml.etree.ElementTree as ET

from bite.tools.check import main as bite_check
from bite.plan.model import load_plan

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
DOCS = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs",
                                                                         "*.md")))


def snippets():
    """(file, xml) of each ```xml block and each inline `<data>...</data>`."""
    found = []
    for path in DOCS:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
        found += [(path, block) for block in re.findall(r"```xml\n(.*?)```", text, re.S)]
        found += [(path, inline) for inline in re.findall(r"`(<data>.*?</data>)`", text)]
    return found


def test_the_docs_show_plans_and_launch_files():
    kinds = [ET.fromstring(xml).tag for _path, xml in snippets()]
    assert "data" in kinds and "launch" in kinds


def test_every_xml_snippet_is_well_formed_and_every_plan_passes_bite_check(tmp_path,
                                                                           capsys):
    plans = []
    for path, xml in snippets():
        root = ET.fromstring(xml)      # raises, naming the snippet's problem
        if root.tag == "data" and root.find("nodes") is not None:
            plan = tmp_path / f"plan{len(plans)}.xml"
            plan.write_text(xml)
            plans.append((path, plan))
    assert plans
    for path, plan in plans:
        assert bite_check([str(plan)]) == 0, (path, capsys.readouterr().out)


def test_the_readmes_dependencies_xml_reads_with_its_plan(tmp_path):
    """The dependencies.xml snippet names a behaviour of the sample's plan."""
    [deps] = [xml for _path, xml in snippets()
              if ET.fromstring(xml).find("behavior") is not None]
    (tmp_path / "dependencies.xml").write_text(deps)
    plan = load_plan(os.path.join(ROOT, "plan.xml"), str(tmp_path / "dependencies.xml"))
    initialize = [n for n in plan.nodes.values() if n.behavior == "Initialize"]
    assert initialize and all("ReachedDestination" in plan.dependency_keys(n.name)
                              for n in initialize)


def test_every_python_snippet_compiles():
    """The Python the docs show (a behaviour, a service node) is Python 3 as written."""
    blocks = []
    for path in DOCS:
        with open(path, encoding="utf-8") as handle:
            blocks += [(path, b) for b in re.findall(r"```python\n(.*?)```", handle.read(),
                                                    re.S)]
    assert blocks
    for path, block in blocks:
        compile(block, path, "exec")

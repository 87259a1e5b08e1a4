"""plan.xml / dependencies.xml parsing and every validation rule."""
import subprocess
import sys

import pytest

from bite.plan.model import ERROR, WARNING, PlanError, check_plan, load_plan
from helpers import ROOT, SAMPLE_DEPS, SAMPLE_PLAN, sample_plan, write

NODE = '''<node nodeName="{name}"><behaviorName>{behavior}</behaviorName>
<allocateMethod>{alloc}</allocateMethod><voteMethod>{vote}</voteMethod>{extra}</node>'''


def plan_xml(nodes, hier=(), seq=(), hier_tag="heirarchical"):
    body = "".join(NODE.format(name=n, behavior=n.title(), alloc=a, vote=v, extra=x)
                   for n, a, v, x in nodes)
    h = "".join(f'<{hier_tag}Edge from="{s}" to="{t}"/>' for s, t in hier)
    q = "".join(f'<sequentialEdge from="{s}" to="{t}"/>' for s, t in seq)
    return (f"<data><nodes>{body}</nodes><{hier_tag}Edges>{h}</{hier_tag}Edges>"
            f"<sequentialEdges>{q}</sequentialEdges></data>")


def errors(problems):
    return [p for p in problems if p.severity == ERROR]


def test_sample_plan_has_exactly_the_spec_nodes_and_edges():
    plan = sample_plan()
    assert list(plan.nodes) == ["initialize", "move_to_destination", "patrol",
                                "search_enemy", "wait_for_information", "attack",
                                "attack_from_side"]
    assert plan.root == "initialize"
    n = plan.nodes
    assert (n["initialize"].behavior, n["initialize"].allocate_method,
            n["initialize"].vote_method) == ("Initialize", "allocate_all", "vote")
    assert n["initialize"].preconds == ("OddNumberOfEnemiesDestroyed",)
    assert n["initialize"].termconds == ("Attack",)
    assert n["move_to_destination"].termconds == ("AllRobotsReachedDestination",)
    assert n["patrol"].allocate_method == "allocate_separate"
    assert n["patrol"].preconds == ("AllRobotsReachedDestination",)
    assert (n["attack"].allocate_method, n["attack"].preconds, n["attack"].termconds) == (
        "allocate_half", ("Attack",), ("EnemyDestroyed",))
    assert n["attack_from_side"].behavior == "AttackFromSide"
    children = {k: v for k, v in plan.children.items() if v}
    assert children == {"initialize": ("move_to_destination",),
                        "patrol": ("wait_for_information", "search_enemy"),
                        "attack": ("attack_from_side",)}
    followers = {k: v for k, v in plan.followers.items() if v}
    assert followers == {"move_to_destination": ("patrol",), "initialize": ("attack",),
                         "attack": ("initialize",)}
    assert dict(plan.dependencies) == {"Initialize": ("ReachedDestination",),
                                       "Patrol": ("EnemyFound",),
                                       "Attack": ("OddNumberOfEnemiesDestroyed",)}


def test_correct_hierarchical_spelling_is_accepted(tmp_path):
    path = write(tmp_path, "plan.xml", plan_xml(
        [("a", "allocate_all", "", ""), ("b", "", "", "")], hier=[("a", "b")],
        hier_tag="hierarchical"))
    assert load_plan(path).children["a"] == ("b",)


@pytest.mark.parametrize("text,needle", [
    ("", "empty"),
    ("<data><nodes>", "not well-formed"),
    ('<?xml version="1.0"?>\n<!DOCTYPE data [<!ENTITY x "y">]>\n<data/>', "DOCTYPE"),
    ("<data></data>", "no <nodes>"),
])
def test_unreadable_files_get_one_clear_error(tmp_path, text, needle):
    path = write(tmp_path, "plan.xml", text) if text else str(tmp_path / "e.xml")
    if not text:
        open(path, "w").close()
    plan, problems = check_plan(path)
    assert plan is None
    assert len(errors(problems)) == 1 and needle in problems[0].message
    assert problems[0].file == path


def test_missing_file_is_an_error_not_a_traceback(tmp_path):
    plan, problems = check_plan(str(tmp_path / "nope.xml"))
    assert plan is None and "cannot read" in problems[0].message


def test_entity_expansion_is_refused(tmp_path):
    text = '<!DOCTYPE d [<!ENTITY lol "lol">]><data><nodes/></data>'
    _plan, problems = check_plan(write(tmp_path, "plan.xml", text))
    assert "refused" in problems[0].message


@pytest.mark.parametrize("nodes,hier,seq,needle", [
    ([("a", "allocate_all", "", ""), ("a", "", "", "")], [], [], "duplicate node name 'a'"),
    ([("a", "", "", "")], [("a", "ghost")], [], "unknown node 'ghost'"),
    ([("a", "", "vote", "")], [], [("a", "ghost")], "unknown node 'ghost'"),
    ([("a", "allocate_all", "", ""), ("b", "allocate_all", "", "")],
     [("a", "b"), ("b", "a")], [], "cycle"),
    ([("a", "", "", ""), ("b", "", "", "")], [("a", "b")], [], "no allocateMethod"),
    ([("a", "", "", ""), ("b", "", "", "")], [], [("a", "b")], "no voteMethod"),
    ([("a", "", "", "<preCond></preCond>")], [], [], "empty <preCond>"),
    ([("a", "", "", "<termCond> </termCond>")], [], [], "empty <termCond>"),
])
def test_each_rule(tmp_path, nodes, hier, seq, needle):
    path = write(tmp_path, "plan.xml", plan_xml(nodes, hier, seq))
    plan, problems = check_plan(path)
    assert plan is None
    assert any(needle in p.message for p in errors(problems)), problems
    assert all(p.line >= 1 for p in problems)


def test_node_without_behavior_name(tmp_path):
    path = write(tmp_path, "plan.xml", '<data><nodes><node nodeName="a">'
                 '<allocateMethod/></node></nodes></data>')
    _plan, problems = check_plan(path)
    assert any("no behaviorName" in p.message for p in problems)


def test_unknown_node_suggests_the_close_name(tmp_path):
    path = write(tmp_path, "plan.xml", plan_xml(
        [("patrol", "allocate_all", "", ""), ("search", "", "", "")], [("patrol", "serch")]))
    _plan, problems = check_plan(path)
    assert "did you mean 'search'" in problems[0].message


def test_three_mistakes_get_three_messages_each_with_its_line(tmp_path):
    text = """
    <data>
      <nodes>
        <node nodeName="a">
          <behaviorName>A</behaviorName>
          <allocateMethod></allocateMethod>
          <voteMethod>vote</voteMethod>
        </node>
        <node nodeName="b">
          <behaviorName>B</behaviorName>
          <preCond></preCond>
        </node>
      </nodes>
      <heirarchicalEdges>
        <heirarchicalEdge from="a" to="b"/>
        <heirarchicalEdge from="a" to="c"/>
      </heirarchicalEdges>
    </data>
    """
    _plan, problems = check_plan(write(tmp_path, "plan.xml", text))
    found = sorted((p.line, p.message.split(";")[0]) for p in errors(problems))
    assert len(found) == 3, found
    assert [line for line, _m in found] == [3, 10, 15]
    assert "no allocateMethod" in found[0][1]
    assert "empty <preCond>" in found[1][1]
    assert "unknown node 'c'" in found[2][1]


def test_dependencies_on_unknown_behaviours_are_warnings(tmp_path):
    deps = write(tmp_path, "dependencies.xml", """
    <data>
      <behavior name="Initialise"><dependency>ReachedDestination</dependency></behavior>
    </data>""")
    plan, problems = check_plan(SAMPLE_PLAN, deps)
    assert plan is not None
    assert [p.severity for p in problems] == [WARNING]
    assert "did you mean 'Initialize'" in problems[0].message and problems[0].line == 2


def test_empty_dependency_is_an_error(tmp_path):
    deps = write(tmp_path, "dependencies.xml",
                 '<data><behavior name="Patrol"><dependency/></behavior></data>')
    plan, problems = check_plan(SAMPLE_PLAN, deps)
    assert plan is None and "empty <dependency>" in problems[0].message


def test_load_plan_raises_with_every_error(tmp_path):
    path = write(tmp_path, "plan.xml", plan_xml(
        [("a", "", "", ""), ("a", "", "", "")], [("a", "x")]))
    with pytest.raises(PlanError) as raised:
        load_plan(path)
    assert len(raised.value.problems) >= 2


def run_check(*args):
    return subprocess.run([sys.executable, f"{ROOT}/scripts/bite_check", *args],
                          capture_output=True, text=True)


def test_bite_check_exit_codes_and_dot(tmp_path):
    ok = run_check(SAMPLE_PLAN, SAMPLE_DEPS)
    assert ok.returncode == 0 and "valid, 7 nodes" in ok.stdout
    bad = run_check(write(tmp_path, "plan.xml", plan_xml([("a", "", "vote", "")],
                                                         seq=[("a", "b")])))
    assert bad.returncode == 1 and "unknown node 'b'" in bad.stdout
    dot = run_check(SAMPLE_PLAN, "--dot")
    assert dot.returncode == 0 and dot.stdout.startswith("digraph plan {")
    assert '"patrol" -> "search_enemy" [color=' in dot.stdout
    assert '"attack" -> "initialize" [style=dashed' in dot.stdout

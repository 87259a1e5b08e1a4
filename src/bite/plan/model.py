"""The plan model: plan.xml and dependencies.xml, parsed and validated.

A plan is P = <B, H, N, b0> (docs/algorithm.md §1): nodes, hierarchical edges (decomposition),
sequential edges (possible followers) and the root, which is the first node of plan.xml.
Validation reports every problem at once, each with file, line and what to do, because a
user fixing a plan wants the whole list, not one traceback per run.
"""
from __future__ import annotations

import difflib
import os
from dataclasses import dataclass, field
from typing import Dict, FrozenSet, Iterable, List, Mapping, Optional, Sequence, Tuple

from bite.plan.xmlread import Element, XmlError, parse_xml

ERROR = "error"
WARNING = "warning"

_NODE_ELEMENTS = {"behaviorName", "allocateMethod", "voteMethod", "preCond", "termCond"}
_HIER_SECTIONS = ("heirarchicalEdges", "hierarchicalEdges")
_HIER_EDGES = ("heirarchicalEdge", "hierarchicalEdge")


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a plan file, located and with a fix."""

    severity: str
    file: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: {self.severity}: {self.message}"


@dataclass(frozen=True)
class PlanNode:
    """One plan node: the behaviour it runs, its methods and its conditions."""

    name: str
    behavior: str
    allocate_method: str = ""
    vote_method: str = ""
    preconds: Tuple[str, ...] = ()
    termconds: Tuple[str, ...] = ()
    line: int = 0


@dataclass(frozen=True)
class Plan:
    """A validated plan with its dependencies (behaviour -> keys it wants to hear about)."""

    nodes: Mapping[str, PlanNode]
    root: str
    children: Mapping[str, Tuple[str, ...]]
    followers: Mapping[str, Tuple[str, ...]]
    dependencies: Mapping[str, Tuple[str, ...]] = field(default_factory=dict)

    def node(self, name: str) -> PlanNode:
        return self.nodes[name]

    def behaviors(self) -> FrozenSet[str]:
        return frozenset(n.behavior for n in self.nodes.values())

    def condition_keys(self) -> FrozenSet[str]:
        """Every key that some node tests: the engine's whole vocabulary."""
        keys = set()
        for node in self.nodes.values():
            keys.update(node.preconds)
            keys.update(node.termconds)
        return frozenset(keys)

    def dependency_keys(self, node: str) -> Tuple[str, ...]:
        """Keys the behaviour of `node` wants to hear about (dependencies.xml)."""
        return self.dependencies.get(self.nodes[node].behavior, ())


class PlanError(Exception):
    """The plan files have errors; `problems` lists all of them."""

    def __init__(self, problems: Sequence[Problem]) -> None:
        super().__init__("\n".join(str(p) for p in problems))
        self.problems = list(problems)


def _suggest(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


class _Collector:
    """Gathers problems for one file."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.problems: List[Problem] = []

    def error(self, line: int, message: str) -> None:
        self.problems.append(Problem(ERROR, self.file, line, message))

    def warning(self, line: int, message: str) -> None:
        self.problems.append(Problem(WARNING, self.file, line, message))


def _read(path: str, out: _Collector) -> Optional[Element]:
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as error:
        out.error(0, f"cannot read the file: {error.strerror}; check the path")
        return None
    try:
        return parse_xml(text)
    except XmlError as error:
        out.error(error.line, f"{error.message}; fix the XML and run bite_check again")
        return None


def _parse_node(element: Element, out: _Collector) -> Optional[PlanNode]:
    name = element.attrib.get("nodeName", "").strip()
    if not name:
        out.error(element.line, "<node> has no nodeName attribute; add nodeName=\"...\"")
        return None
    behavior_el = element.find("behaviorName")
    behavior = behavior_el.text if behavior_el is not None else ""
    if not behavior:
        out.error(element.line, f"node '{name}' has no behaviorName; add "
                  "<behaviorName>ClassName</behaviorName> naming a registered behaviour")
    conditions: Dict[str, List[str]] = {"preCond": [], "termCond": []}
    for child in element.children:
        if child.tag in conditions:
            if not child.text:
                out.error(child.line, f"empty <{child.tag}> in node '{name}'; write the "
                          "condition's key inside it or remove the element")
            else:
                conditions[child.tag].append(child.text)
        elif child.tag not in _NODE_ELEMENTS:
            out.warning(child.line, f"unknown element <{child.tag}> in node '{name}' is "
                        f"ignored{_suggest(child.tag, _NODE_ELEMENTS)}")

    def text_of(tag: str) -> str:
        found = element.find(tag)
        return found.text if found is not None else ""

    return PlanNode(name=name, behavior=behavior, allocate_method=text_of("allocateMethod"),
                    vote_method=text_of("voteMethod"),
                    preconds=tuple(conditions["preCond"]),
                    termconds=tuple(conditions["termCond"]), line=element.line)


def _parse_edges(root: Element, sections: Sequence[str], edge_tags: Sequence[str],
                 nodes: Mapping[str, PlanNode], out: _Collector) -> List[Tuple[str, str, int]]:
    edges: List[Tuple[str, str, int]] = []
    for section in root.children:
        if section.tag not in sections:
            continue
        for edge in section.children:
            if edge.tag not in edge_tags:
                out.warning(edge.line, f"unknown element <{edge.tag}> in <{section.tag}> is "
                            f"ignored{_suggest(edge.tag, edge_tags)}")
                continue
            source = edge.attrib.get("from", "").strip()
            target = edge.attrib.get("to", "").strip()
            if not source or not target:
                out.error(edge.line, f"<{edge.tag}> needs both from=\"...\" and to=\"...\"")
                continue
            bad = False
            for end in (source, target):
                if end not in nodes:
                    out.error(edge.line, f"edge {source} -> {target} names unknown node "
                              f"'{end}'{_suggest(end, nodes)}; declare it under <nodes>")
                    bad = True
            if not bad:
                edges.append((source, target, edge.line))
    return edges


def _find_cycle(children: Mapping[str, Sequence[str]]) -> Optional[List[str]]:
    """A cycle of hierarchical edges as a path, or None."""
    state: Dict[str, int] = {}
    path: List[str] = []

    def visit(name: str) -> Optional[List[str]]:
        state[name] = 1
        path.append(name)
        for child in children.get(name, ()):
            if state.get(child) == 1:
                return path[path.index(child):] + [child]
            if child not in state:
                found = visit(child)
                if found:
                    return found
        path.pop()
        state[name] = 2
        return None

    for start in children:
        if start not in state:
            found = visit(start)
            if found:
                return found
    return None


def _parse_plan(path: str, out: _Collector) -> Optional[Plan]:
    root = _read(path, out)
    if root is None:
        return None
    if root.tag != "data":
        out.error(root.line, f"the root element is <{root.tag}>; plan.xml starts with <data>")
    nodes: Dict[str, PlanNode] = {}
    sections = root.find_all("nodes")
    if not sections or not any(s.find_all("node") for s in sections):
        out.error(root.line, "no <nodes><node nodeName=...> found; a plan needs at least "
                  "one node (the first one is the root)")
        return None
    for section in sections:
        for element in section.find_all("node"):
            node = _parse_node(element, out)
            if node is None:
                continue
            if node.name in nodes:
                out.error(element.line, f"duplicate node name '{node.name}' (first on line "
                          f"{nodes[node.name].line}); rename one of them")
                continue
            nodes[node.name] = node
    if not nodes:
        return None
    hier = _parse_edges(root, _HIER_SECTIONS, _HIER_EDGES, nodes, out)
    seq = _parse_edges(root, ("sequentialEdges",), ("sequentialEdge",), nodes, out)
    children: Dict[str, List[str]] = {n: [] for n in nodes}
    followers: Dict[str, List[str]] = {n: [] for n in nodes}
    for source, target, _line in hier:
        if target not in children[source]:
            children[source].append(target)
    for source, target, _line in seq:
        if target not in followers[source]:
            followers[source].append(target)
    cycle = _find_cycle(children)
    if cycle:
        line = next(l for s, t, l in hier if s == cycle[0] and t == cycle[1])
        out.error(line, "hierarchical edges form a cycle " + " -> ".join(cycle) +
                  "; a node cannot be its own descendant (use a sequential edge to repeat)")
    for name, node in nodes.items():
        if children[name] and not node.allocate_method:
            out.error(node.line, f"node '{name}' has hierarchical children but no "
                      "allocateMethod; add <allocateMethod>allocate_all</allocateMethod> "
                      "or the name of your allocation service")
        if followers[name] and not node.vote_method:
            out.error(node.line, f"node '{name}' has sequential followers but no voteMethod; "
                      "add <voteMethod>vote</voteMethod> or the name of your vote service")
    return Plan(nodes=nodes, root=next(iter(nodes)),
                children={k: tuple(v) for k, v in children.items()},
                followers={k: tuple(v) for k, v in followers.items()})


def _parse_dependencies(path: str, behaviors: FrozenSet[str],
                        out: _Collector) -> Dict[str, Tuple[str, ...]]:
    root = _read(path, out)
    deps: Dict[str, List[str]] = {}
    if root is None:
        return {}
    if root.tag != "data":
        out.error(root.line, f"the root element is <{root.tag}>; dependencies.xml starts "
                  "with <data>")
    for element in root.children:
        if element.tag != "behavior":
            out.warning(element.line, f"unknown element <{element.tag}> is ignored; write "
                        "<behavior name=\"...\"><dependency>key</dependency></behavior>")
            continue
        name = element.attrib.get("name", "").strip()
        if not name:
            out.error(element.line, "<behavior> has no name attribute; add name=\"...\"")
            continue
        if behaviors and name not in behaviors:
            out.warning(element.line, f"behaviour '{name}' is not used by any plan node"
                        f"{_suggest(name, behaviors)}; its dependencies are ignored")
        keys = deps.setdefault(name, [])
        for dep in element.children:
            if dep.tag != "dependency":
                out.warning(dep.line, f"unknown element <{dep.tag}> in <behavior> is ignored"
                            f"{_suggest(dep.tag, ['dependency'])}")
            elif not dep.text:
                out.error(dep.line, f"empty <dependency> in behaviour '{name}'; write the "
                          "key inside it or remove the element")
            elif dep.text not in keys:
                keys.append(dep.text)
    return {k: tuple(v) for k, v in deps.items()}


def check_plan(plan_path: str, deps_path: Optional[str] = None
               ) -> Tuple[Optional[Plan], List[Problem]]:
    """Parse and validate; the plan is None when there is any error."""
    plan_out = _Collector(os.path.basename(plan_path) if plan_path else "plan.xml")
    plan_out.file = plan_path
    plan = _parse_plan(plan_path, plan_out)
    problems = plan_out.problems
    deps: Dict[str, Tuple[str, ...]] = {}
    if deps_path is not None:
        deps_out = _Collector(deps_path)
        deps = _parse_dependencies(deps_path, plan.behaviors() if plan else frozenset(),
                                   deps_out)
        problems = problems + deps_out.problems
    if plan is None or any(p.severity == ERROR for p in problems):
        return None, problems
    return Plan(plan.nodes, plan.root, plan.children, plan.followers, deps), problems


def load_plan(plan_path: str, deps_path: Optional[str] = None) -> Plan:
    """The plan, or PlanError listing every error (warnings are dropped here)."""
    plan, problems = check_plan(plan_path, deps_path)
    if plan is None:
        raise PlanError([p for p in problems if p.severity == ERROR])
    return plan


def package_plan_paths(package_dir: str) -> Tuple[str, Optional[str]]:
    """plan.xml and (if present) dependencies.xml at a package's root."""
    deps = os.path.join(package_dir, "dependencies.xml")
    return (os.path.join(package_dir, "plan.xml"), deps if os.path.exists(deps) else None)

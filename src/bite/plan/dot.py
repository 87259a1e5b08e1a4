"""The plan as Graphviz: hierarchical edges solid, sequential edges dashed, each node
labelled with its behaviour, methods and conditions."""
from __future__ import annotations

from typing import List

from bite.plan.model import Plan


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def plan_to_dot(plan: Plan) -> str:
    lines: List[str] = ["digraph plan {", "  rankdir=TB;",
                        '  node [shape=box, style="rounded,filled", fillcolor="#eef3fb", '
                        'fontname="Helvetica", fontsize=10];']
    for node in plan.nodes.values():
        rows = [node.name, f"behaviour: {node.behavior}"]
        if node.allocate_method:
            rows.append(f"allocate: {node.allocate_method}")
        if node.vote_method:
            rows.append(f"vote: {node.vote_method}")
        rows += [f"pre: {c}" for c in node.preconds]
        rows += [f"term: {c}" for c in node.termconds]
        extra = ', penwidth=2, fillcolor="#d9e7fb"' if node.name == plan.root else ""
        lines.append(f"  {_quote(node.name)} [label={_quote(chr(10).join(rows))}{extra}];")
    for parent, children in plan.children.items():
        for child in children:
            lines.append(f"  {_quote(parent)} -> {_quote(child)} [color=\"#3060a0\"];")
    for source, followers in plan.followers.items():
        for target in followers:
            lines.append(f"  {_quote(source)} -> {_quote(target)} [style=dashed, "
                         'color="#b04020", constraint=false, label="next", fontsize=8];')
    lines.append("}")
    return "\n".join(lines) + "\n"

"""The bite_explore section of bench/RESULTS.md, from results.json's `explore` rows
(bench/explore.py writes them)."""
from __future__ import annotations

from typing import List


def explore_section(results: dict) -> List[str]:
    rows = results.get("explore", [])
    if not rows:
        return []
    lines = ["", "## Every interleaving to a bound (bench/explore.py: bite_explore on the "
                 "sample)", "",
             "| robots | losses | kills | budget | took | states | transitions | depth reached | "
             "left unexpanded | liveness checked from | violations | peak memory |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in sorted(rows, key=lambda r: (r["robots"], r["losses"], r["kills"],
                                          r["budget"])):
        lines.append(
            f"| {row['robots']} | {row['losses']} | {row['kills']} | {row['budget']:g} s | "
            f"{row.get('took', row['budget']):g} s | "
            f"{row['states']:,} | {row['transitions']:,} | {row['depth']} | "
            f"{row['frontier']:,} | {row['continued']:,} | {row['violations']} | "
            f"{row['peak_mib']:,} MiB |")
    lines += ["", "Breadth first, without symmetry or partial-order reduction: the budget "
                  "reaches a few steps from the start (the first barriers, and the losses "
                  "and deaths around them), and a quarter of it checks the continuation "
                  "(the fault-free run to the end of the plan) from the states left "
                  "unexpanded, as far as it goes. What each row checked: "
                  "docs/guarantees.md."]
    when = sorted({row["measured"] for row in rows if row.get("measured")})
    if when:
        lines += ["", "Measured " + "; ".join(when) + "."]
    return lines

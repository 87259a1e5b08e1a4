"""`bite_report run.bag [more.bag ...] -o report.html [--png report.png]`: a recorded run as one page.

Read with rosbags (no ROS needed). The page is self-contained (inline SVG, no scripts):
one lane per robot with a bar per running entry (coloured by plan node, labelled with its
params, stacked by depth), decision and failure markers, a strip of knowledge traffic, and
tables: summary (transitions, how long the team took to agree, messages by kind), every
decision, every entry.
"""
from __future__ import annotations

import argparse
import html
import os
import shutil
import subprocess
import sys
from collections import defaultdict
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

from bite.runs.bagtrace import BagEvent, BagRun, merged, read_bag
from bite.team.barriernames import NEXT, kind_of
from bite.team.eventkinds import (DECISION, DISAGREEMENT, FAILURE, HALT, MERGE, READMIT, START,
                                  STOP, TEAM_NEWS)

PALETTE = ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948", "#b07aa1",
           "#ff9da7", "#9c755f", "#86bcb6", "#d37295", "#a0cbe8"]


@dataclass
class Bar:
    robot: str
    node: str
    params: str
    entry: str
    team: Tuple[str, ...]
    start: float
    stop: Optional[float]
    depth: int


COLOURS: Dict[str, str] = {}


def colour(node: str) -> str:
    """A distinct colour per plan node, in the order nodes first appear."""
    return COLOURS.setdefault(node, PALETTE[len(COLOURS) % len(PALETTE)])


def bars_of(events: List[BagEvent]) -> List[Bar]:
    open_bars: Dict[Tuple[str, str], Bar] = {}
    depth: Dict[str, List[str]] = defaultdict(list)
    bars = []
    for e in events:
        key = (e.robot, e.entry)
        if e.kind == START:
            level = len(depth[e.robot])
            depth[e.robot].append(e.entry)
            bar = Bar(e.robot, e.node, e.params, e.entry, e.team, e.stamp, None, level)
            open_bars[key] = bar
            bars.append(bar)
        elif e.kind == STOP and key in open_bars:
            open_bars.pop(key).stop = e.stamp
            if e.entry in depth[e.robot]:
                depth[e.robot].remove(e.entry)
    return bars


def barrier_of(e: BagEvent) -> str:
    """The event's barrier (in a bag recorded before events had the field, the first
    word of the detail, where decisions put it)."""
    return e.barrier or e.detail.split(" ", 1)[0].rstrip(":")


def agreement_spreads(events: List[BagEvent]) -> List[float]:
    """Per vote barrier: from the first to the last robot's DECISION."""
    times: Dict[str, List[float]] = defaultdict(list)
    for e in events:
        if e.kind == DECISION and kind_of(barrier_of(e)) == NEXT:
            times[barrier_of(e)].append(e.stamp)
    return [max(t) - min(t) for t in times.values() if len(t) > 1]


def _pct(values: List[float], q: float) -> str:
    if not values:
        return "n/a"
    ordered = sorted(values)
    return f"{1000 * ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))]:.1f} ms"


@dataclass(frozen=True)
class _Scale:
    """Seconds of the run to x pixels of the timeline."""

    start: float
    span: float
    left: int
    width: int

    def x(self, t: float) -> float:
        return self.left + (t - self.start) / self.span * (self.width - self.left - 10)


MARKED = (DECISION, *TEAM_NEWS, HALT)


def _bars(bars: List[Bar], robot: str, top: int, row_h: int, scale: _Scale,
          end: float) -> List[str]:
    """One robot's entries as bars, one row per stack depth."""
    out = []
    for bar in (b for b in bars if b.robot == robot):
        x0, x1 = scale.x(bar.start), scale.x(bar.stop if bar.stop is not None else end)
        y = top + 4 + bar.depth * row_h
        label = bar.node + (f" ({bar.params})" if bar.params else "")
        tip = (f"{robot}: {label} team [{', '.join(bar.team)}] entry {bar.entry} "
               f"{bar.start - scale.start:.2f}-{(bar.stop or end) - scale.start:.2f} s")
        out.append(f'<g><title>{html.escape(tip)}</title><rect x="{x0:.1f}" y="{y}" '
                   f'width="{max(x1 - x0, 1):.1f}" height="{row_h - 3}" rx="3" '
                   f'fill="{colour(bar.node)}" opacity="0.9"/>')
        if x1 - x0 > 7 * len(label):
            out.append(f'<text x="{x0 + 3:.1f}" y="{y + 10}" fill="white">'
                       f'{html.escape(label)}</text>')
        out.append("</g>")
    return out


def _marks(run: BagRun, robot: str, cy: float, scale: _Scale) -> List[str]:
    """One robot's decisions, failures, repairs and halt as marks on its lane."""
    out = []
    for e in run.events:
        if e.robot != robot or e.kind not in MARKED:
            continue
        cx = scale.x(e.stamp)
        tip = html.escape(f"{robot} {e.kind} {e.node} [{', '.join(e.team)}] "
                          f"{e.params} {e.detail}")
        if e.kind == DECISION:
            out.append(f'<path d="M{cx:.1f},{cy - 5} l4,7 l-8,0 z" fill="#333">'
                       f'<title>{tip}</title></path>')
        elif e.kind in TEAM_NEWS:
            mark, fill = {FAILURE: ("✕", "#d00"), DISAGREEMENT: ("≠", "#c60"),
                          READMIT: ("↺", "#080"), MERGE: ("⋈", "#080")}[e.kind]
            out.append(f'<text x="{cx:.1f}" y="{cy + 3}" fill="{fill}" font-size="13" '
                       f'text-anchor="middle">{mark}<title>{tip}</title></text>')
        else:
            out.append(f'<rect x="{cx - 3:.1f}" y="{cy - 5}" width="6" height="8" '
                       f'fill="#000"><title>{tip}</title></rect>')
    return out


def _knowledge(run: BagRun, top: int, strip_h: int, scale: _Scale) -> List[str]:
    """FACT messages over time, as a histogram strip under the lanes."""
    out = [f'<text x="6" y="{top + 14}" font-weight="bold">knowledge</text>']
    bins = [0] * 200
    for msg in run.team:
        if msg.kind == "FACT":
            bins[min(199, int((msg.stamp - scale.start) / scale.span * 200))] += 1
    peak = max(bins + [1])
    step = (scale.width - scale.left - 10) / 200
    for i, count in enumerate(bins):
        if count:
            h = (strip_h - 6) * count / peak
            bx = scale.left + i * (scale.width - scale.left - 10) / 200
            out.append(f'<rect x="{bx:.1f}" y="{top + strip_h - h:.1f}" '
                       f'width="{step:.1f}" height="{h:.1f}" fill="#888">'
                       f'<title>{count} FACT messages</title></rect>')
    return out


def timeline_svg(run: BagRun, width: int = 1200) -> str:
    robots = run.robots()
    bars = bars_of(run.events)
    start = min([e.stamp for e in run.events] + [run.start or 0])
    end = max([e.stamp for e in run.events] + [run.end or start + 1])
    scale = _Scale(start, max(end - start, 1e-6), 110, width)
    row_h = 16
    lane_h = (max([b.depth for b in bars] + [0]) + 1) * row_h + 18
    strip_h = 40
    height = 30 + lane_h * len(robots) + strip_h + 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="Helvetica, Arial, sans-serif" font-size="10">']
    for i in range(11):
        t = start + scale.span * i / 10
        out.append(f'<line x1="{scale.x(t):.1f}" y1="20" x2="{scale.x(t):.1f}" '
                   f'y2="{height - 20}" stroke="#eee"/>')
        out.append(f'<text x="{scale.x(t):.1f}" y="14" text-anchor="middle" fill="#666">'
                   f'{t - start:.1f} s</text>')
    for lane, robot in enumerate(robots):
        top = 24 + lane * lane_h
        out.append(f'<rect x="0" y="{top}" width="{width}" height="{lane_h - 4}" '
                   f'fill="{"#fafafa" if lane % 2 else "#f3f5f8"}"/>')
        out.append(f'<text x="6" y="{top + 14}" font-weight="bold">{html.escape(robot)}</text>')
        out += _bars(bars, robot, top, row_h, scale, end)
        out += _marks(run, robot, top + lane_h - 8, scale)
    out += _knowledge(run, 24 + lane_h * len(robots) + 6, strip_h, scale)
    out.append("</svg>")
    return "\n".join(out)


def _message_counts(run: BagRun) -> Tuple[Dict[str, int], Dict[str, int]]:
    """Team messages by kind, and messages the robots dropped, by cause."""
    kinds: Dict[str, int] = defaultdict(int)
    for msg in run.team:
        kinds[msg.kind] += 1
    drops: Dict[str, int] = defaultdict(int)
    for counters in run.counters.values():
        for cause, n in counters.get("dropped", {}).items():
            drops[cause] += n
    return kinds, drops


def render(run: BagRun, title: str) -> str:
    robots = run.robots()
    for bar in bars_of(run.events):
        colour(bar.node)
    decisions = [e for e in run.events if e.kind == DECISION]
    votes = {barrier_of(e) for e in decisions if kind_of(barrier_of(e)) == NEXT}
    spreads = agreement_spreads(run.events)
    kinds, drops = _message_counts(run)
    start = min(e.stamp for e in run.events)
    esc = html.escape
    rows = [f"<tr><td>{e.stamp - start:.3f}</td><td>{esc(e.robot)}</td>"
            f"<td>{esc(barrier_of(e))}</td><td>{esc(e.node)}</td>"
            f"<td>{esc(', '.join(e.team))}</td><td>{esc(e.params)}</td></tr>"
            for e in decisions]
    entry_rows = [f"<tr><td>{esc(b.robot)}</td><td>{esc(b.node)}</td><td>{esc(b.params)}</td>"
                  f"<td>{esc(', '.join(b.team))}</td><td>{esc(b.entry)}</td>"
                  f"<td>{b.start - start:.3f}</td><td>"
                  f"{'' if b.stop is None else f'{b.stop - start:.3f}'}</td></tr>"
                  for b in bars_of(run.events)]
    failures = [f"<li>{e.stamp - start:.3f} s {esc(e.robot)}: {esc(e.kind.lower())} "
                f"{esc(e.node)} {esc(e.detail)}</li>" for e in run.events
                if e.kind in TEAM_NEWS]
    legend = "".join(f'<span style="background:{colour(n)}">{esc(n)}</span> '
                     for n in sorted({b.node for b in bars_of(run.events)}))
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{esc(title)}</title>
<style>
body {{ font-family: Helvetica, Arial, sans-serif; margin: 24px; color: #222; }}
table {{ border-collapse: collapse; margin: 8px 0 24px; font-size: 12px; }}
td, th {{ border: 1px solid #ddd; padding: 3px 8px; text-align: left; }}
th {{ background: #f0f3f7; }}
.legend span {{ color: white; padding: 2px 6px; border-radius: 3px; margin-right: 4px;
               font-size: 12px; }}
</style></head><body>
<h1>{esc(title)}</h1>
<p>{len(robots)} robots ({esc(', '.join(robots))}), {run.end - run.start:.1f} s recorded,
{len(decisions)} decisions, {len(votes)} transitions.</p>
<div class="legend">{legend}</div>
{timeline_svg(run)}
<h2>Summary</h2>
<table>
<tr><th>transitions (vote barriers)</th><td>{len(votes)}</td></tr>
<tr><th>time for the whole team to decide (first to last robot), p50 / p95</th>
<td>{_pct(spreads, 0.5)} / {_pct(spreads, 0.95)} over {len(spreads)}</td></tr>
<tr><th>team messages by kind</th><td>{esc(', '.join(f'{k} {v}' for k, v in sorted(kinds.items())))}</td></tr>
<tr><th>messages dropped, by cause</th><td>{esc(', '.join(f'{k} {v}' for k, v in sorted(drops.items())) or 'none')}</td></tr>
<tr><th>failures</th><td>{len(failures)}</td></tr>
</table>
{'<h2>Failures</h2><ul>' + ''.join(failures) + '</ul>' if failures else ''}
<h2>Decisions</h2>
<table><tr><th>time (s)</th><th>robot</th><th>barrier</th><th>node</th><th>team</th>
<th>params</th></tr>{''.join(rows)}</table>
<h2>Entries</h2>
<table><tr><th>robot</th><th>node</th><th>params</th><th>team</th><th>entry</th>
<th>start (s)</th><th>stop (s)</th></tr>{''.join(entry_rows)}</table>
</body></html>
"""


def screenshot(page: str, png: str) -> Optional[str]:
    """The page as PNG through headless Chromium; an error text when it cannot."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        return "--png needs Chromium (apt-get install chromium)"
    done = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                           "--no-first-run", "--disable-background-networking",
                           "--disable-component-update", "--disable-sync",
                           "--hide-scrollbars", f"--screenshot={os.path.abspath(png)}",
                           "--window-size=1300,1100", "file://" + os.path.abspath(page)],
                          capture_output=True, text=True, timeout=120)
    return None if done.returncode == 0 and os.path.exists(png) else done.stderr[-400:]


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_report", description=__doc__.split("\n")[0])
    parser.add_argument("bags", nargs="+", metavar="bag",
                        help="the run's bag; with a master per robot, one bag per master")
    parser.add_argument("-o", "--output", default="report.html")
    parser.add_argument("--png", help="also write a PNG picture of the page")
    args = parser.parse_args(argv)
    runs = []
    for bag in args.bags:
        try:
            runs.append(read_bag(bag))
        except Exception as error:  # noqa: BLE001 - any unreadable bag gets one message
            print(f"bite_report: cannot read {bag}: {error}", file=sys.stderr)
            return 1
    run = merged(runs) if len(runs) > 1 else runs[0]
    if not run.events:
        print(f"bite_report: {' '.join(args.bags)} holds no bite/events; record with "
              "sample.launch record:=true or rosbag record the robots' bite/events",
              file=sys.stderr)
        return 1
    names = " + ".join(os.path.basename(bag) for bag in args.bags)
    with open(args.output, "w", encoding="utf-8") as handle:
        handle.write(render(run, f"BITE run {names}"))
    print(args.output)
    if args.png:
        problem = screenshot(args.output, args.png)
        if problem:
            print(f"bite_report: {problem}", file=sys.stderr)
            return 2
        print(args.png)
    return 0

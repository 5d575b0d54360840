#!/usr/bin/env python3
"""stepbench report: results (JSON lines from `stepbench run`) to a Markdown
and an offline HTML report with plots (PNG and SVG), written atomically.

    make_report.py RESULTS.jsonl... -o DIR

Run by `stepbench report`, with the project's virtual environment (setup.sh
makes it; matplotlib from PyPI)."""

import argparse
import base64
import html
import json
import math
import os
import re
import sys
import tempfile
from collections import defaultdict

try:
    import matplotlib
except ImportError:
    sys.exit(f"stepbench report: {sys.executable} has no matplotlib; "
             "set STEPBENCH_PYTHON to a Python with matplotlib (./setup.sh makes one in .venv)")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

from verdict import render_verdict  # noqa: E402  (reports/verdict.py, beside this script)
from contact_section import render_contact  # noqa: E402  (reports/contact_section.py)

PROBLEMS = ("skipped", "crashed", "timeout", "failed")


MACHINE_FIELDS = ("cpu", "cores", "memory_bytes", "kernel", "compiler")  # what makes timings comparable


def machine_key(m):
    return tuple(m.get(k) for k in MACHINE_FIELDS)


def load(paths):
    """Machine records and case lines of every file; later lines for the
    same case replace earlier ones (a resumed or merged run). Each case is
    tagged with the machine its file's (latest) machine record names,
    `_machine`: "M1", "M2", ... in the order machines first appear, so a
    report merging shards of several machines can say whose timing is whose."""
    machines, cases, labels = [], {}, {}
    for path in paths:
        current = None
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                line = line.strip()
                if not line:
                    continue
                try:
                    record = json.loads(line)
                except json.JSONDecodeError as e:
                    sys.exit(f"stepbench report: {path}:{number}: not a JSON line ({e.msg})")
                if record.get("record") == "machine":
                    machines.append(record)
                    current = labels.setdefault(machine_key(record), f"M{len(labels) + 1}")
                    record["_machine"] = current
                elif "case" in record:
                    record["_machine"] = current
                    cases[record["case"]] = record
                else:
                    sys.exit(f"stepbench report: {path}:{number}: neither a machine record nor a case")
    if not machines and not cases:
        sys.exit("stepbench report: no results in " + ", ".join(paths))
    return machines, list(cases.values())


COLOURS = plt.get_cmap("tab20")  # more curves than tab10's ten colours
# a marker per engine: with more curves than colours, two curves sharing a colour still differ
MARKERS = {"core": "o-", "ode": "s-", "bullet": "^-", "box2d": "D-", "box2d3": "d-", "chipmunk": "p-", "jolt": "v-",
           "mujoco": "P-", "physx": "X-", "rapier": "<-", "simbody": ">-"}


def style(name):
    """Marker by engine, so a colour shared by two curves is still told apart."""
    return MARKERS.get(name.split("/")[0], "o-")


def limit_cell(c):
    """A measured stability limit, or "> dt_max" when none was found below it."""
    return f"{c['limit_dt']:.4g}" if c.get("limit_dt") else f"> {c.get('bounded_at'):.4g}"


def capped_cell(c):
    """The evidence of a capped growth: where the run stayed bounded while a
    perturbation of its start grew (null: the perturbed run left the bound)."""
    if not c.get("capped_dt"):
        return ""
    growth = c.get("capped_growth")
    return (f"bounded to {c['capped_dt']:.4g} s, perturbation × {growth:.2g}" if growth is not None
            else f"bounded to {c['capped_dt']:.4g} s, its perturbed start unbounded")


def ratio_cell(c):
    """Measured limit over the theoretical one, where both exist."""
    return f"{c['limit_dt'] / c['theory_dt']:.3f}" if c.get("limit_dt") and c.get("theory_dt") else "—"


def growth_cell(c):
    """How fast a perturbation of the start grew a step at the limit and just
    past it, beside the scene's own (perturbation.h); "" without the test."""
    if c.get("growth_per_step") is None and c.get("unbounded_growth_per_step") is None:
        return ""
    def rate(g):
        return "—" if g is None else ("decays to 0" if g == 0 else f"{g:.5f}")
    own = c.get("own_growth_per_step")
    return (f"{rate(c.get('growth_per_step'))} / {rate(c.get('unbounded_growth_per_step'))}"
            + (f" (own {rate(own)})" if own is not None else ""))


def limit_note(c):
    """Why a measured limit lies more than 3 % from its theory, from the
    record's own evidence; "" within 3 % or without a theory."""
    if not c.get("limit_dt") or not c.get("theory_dt"):
        return ""
    ratio = c["limit_dt"] / c["theory_dt"]
    if abs(ratio - 1.0) <= 0.03:
        return ""
    if c.get("step_failure") and ratio < 1.0:
        return "limited by steps the engine could not take, not by growth"
    past = c.get("unbounded_growth_per_step")
    if ratio < 1.0:
        return (f"a perturbation grew {past:.5f}× a step just past the measured limit, faster than the scene's own"
                if past is not None else "the run left the bound below the theory's limit")
    if c.get("growth_per_step") is None:
        return ("no perturbation test on this scene (its own motion amplifies perturbations), so the bound alone "
                "decides and a capped growth can pass it")
    return (f"at the measured limit a perturbation grows {c['growth_per_step']:.5f}× a step, below the 1.5× over "
            "the run the test can tell from the scene's own growth: a longer run would bring the limit down")


def theory_cell(c):
    """The stability theory of a case as a table cell."""
    kind = c.get("theory")
    if kind == "limit":
        return f"{c['theory_dt']:.4g}"
    return {"unconditional": "none (A-stable)", "never": "unstable undamped"}.get(kind, "—")


def timing_ms(c, *keys):
    """A case's time in ms (its median; for several keys, their sum) and the
    fastest and slowest of its repeats (each repeat's sum of the keys)."""
    median = sum(c[k] for k in keys) / 1e6
    lists = [c.get(k + "_repeats") for k in keys]
    if all(lists):
        totals = [sum(v) / 1e6 for v in zip(*lists)]
    elif all(k + "_min" in c for k in keys):  # a file from before every repeat was kept
        totals = [sum(c[k + "_min"] for k in keys) / 1e6, sum(c[k + "_max"] for k in keys) / 1e6]
    else:
        totals = [median]
    return median, min(totals), max(totals)


def repeats_cell(c):
    """How many repeats a time rests on, and the runs back to back in each."""
    inner = c.get("inner_runs", 1)
    return f"{c.get('repeats', 1)} × {inner}" if inner > 1 else f"{c.get('repeats', 1)}"


def timing_note(timed):
    """One sentence: what the times of these cases rest on."""
    repeats = sorted({c.get("repeats", 1) for c in timed})
    counts = f"{repeats[0]}" if len(repeats) == 1 else f"{repeats[0]} to {repeats[-1]}"
    return (f"Each time is the median of {counts} timed repeats per case (the repeats column), with a bar from the "
            "fastest to the slowest repeat. The cases a group compares at one point were timed together: each "
            "warmed up once untimed, then repeat r of every case before repeat r + 1 of any, so drift on the "
            "machine spreads over all of them. A run under 5 ms is run back to back until a repeat lasts 5 ms "
            "(repeats × inner runs); its time is one run's.")


def label(c):
    options = "".join(f" {k}={v}" for k, v in (c.get("options") or {}).items())
    return f"{c['engine']}/{c['method']}{options}"


def pareto(points):
    """The non-dominated (time, error) points: no other is both faster and
    more accurate."""
    front, best = [], math.inf
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


PANEL_CURVES = 6  # curves one panel holds: more, and eleven engines' curves overlap past telling apart


def panels(names):
    """The curve names of one plot in groups of at most PANEL_CURVES, one
    panel each: an engine's curves together, the core's first (the
    baseline the others are read against), an engine with more curves than
    a panel holds split evenly over panels of its own, the rest packed in
    alphabetical order."""
    if len(names) <= PANEL_CURVES:
        return [sorted(names)]
    by_engine = defaultdict(list)
    for name in sorted(names):
        by_engine[name.split("/")[0]].append(name)
    groups, current = [], []
    for engine in sorted(by_engine, key=lambda e: (e != "core", e)):
        mine = by_engine[engine]
        if len(current) + len(mine) > PANEL_CURVES and current:
            groups.append(current)
            current = []
        if len(mine) > PANEL_CURVES:
            size = math.ceil(len(mine) / math.ceil(len(mine) / PANEL_CURVES))
            groups += [mine[k:k + size] for k in range(0, len(mine), size)]
        else:
            current += mine
    return groups + ([current] if current else [])


def panel_figure(names):
    """A figure for the curves `names`: one panel when they fit in one (at
    the size of the report's other plots), else a panel per group of
    panels(), two columns on shared axes so the panels compare at a glance
    (10 in wide: the page's width, shown at about its own size). Returns the
    figure and each group with its panel, in reading order."""
    groups = panels(names)
    columns = 1 if len(groups) == 1 else 2
    rows = math.ceil(len(groups) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(7, 4.5) if columns == 1 else (10, 4.2 * rows),
                             sharex=True, sharey=True, squeeze=False)
    for ax in axes.flat[len(groups):]:
        ax.remove()  # an odd panel count leaves one cell empty
    return fig, list(zip(groups, axes.flat))


def finish_panels(fig, grid, title, xlabel, ylabel, note):
    """Titles, axis labels and legends of a panel_figure, then its layout.
    One panel: the legend on its right, as on the report's other plots.
    Several: each legend above its panel, where it covers nothing and names
    the panel's engines, and `note` (what the grey and dashed lines are)
    under the figure's title."""
    if len(grid) == 1:
        ax = grid[0][1]
        ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))  # saving's tight box takes it in
        return
    for k, (_, ax) in enumerate(grid):
        ax.tick_params(labelsize=8)
        ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
        if k % 2 == 0:
            ax.set_ylabel(ylabel)
        if k + 2 >= len(grid):  # the lowest panel of its column
            ax.set_xlabel(xlabel)
            ax.xaxis.set_tick_params(labelbottom=True)  # sharex hid it on a panel above an empty cell
    fig.suptitle(f"{title}\n{note}", fontsize=10)
    fig.tight_layout()


def grey_others(ax, series, group, plot):
    """Every curve of `series` (name: xs, ys) outside `group` in light grey
    behind the panel's own, unlabelled: where the group stands among all
    engines still shows. `plot` is the axes' method to draw with."""
    for name, (xs, ys) in sorted(series.items()):
        if name not in group:
            getattr(ax, plot)(xs, ys, ".-", color="0.8", linewidth=0.8, markersize=2, zorder=1)


def accuracy_figure(scene, curves):
    """Error against run time: `curves` maps engine/method to its points
    (median, fastest, slowest time in ms, max error in m, dt in s), in the
    panels of panel_figure, each with the Pareto front of all engines."""
    for pts in curves.values():
        pts.sort(key=lambda p: -p[4])  # largest dt first: the curve runs from fast and coarse to slow and fine
    fig, grid = panel_figure(list(curves))
    front = pareto([(p[0], p[3]) for pts in curves.values() for p in pts])
    series = {name: ([p[0] for p in pts], [p[3] for p in pts]) for name, pts in curves.items()}
    for group, ax in grid:
        grey_others(ax, series, group, "loglog")
        for i, name in enumerate(group):  # tab10 ("C0"…): a panel's PANEL_CURVES colours all differ
            pts = curves[name]
            ax.errorbar(*series[name], xerr=[[p[0] - p[1] for p in pts], [p[2] - p[0] for p in pts]],
                        fmt=style(name), label=name, markersize=4, color=f"C{i}", elinewidth=0.8, capsize=2,
                        zorder=3)
        ax.loglog([p[0] for p in front], [p[1] for p in front], "k--", linewidth=1, zorder=4,
                  label="Pareto front" if len(grid) == 1 else None)  # several panels: the note names it
    finish_panels(fig, grid, f"{scene}: error against run time" if len(grid) > 1 else scene,
                  "wall time of the stepping loop (ms)", "max position error (m)",
                  "dashed: the Pareto front of all engines; grey: the curves of the other panels")
    fig.canvas.draw()  # labels are placed against the laid-out axes, in pixels
    for group, ax in grid:
        label_ends(fig, ax, [(curves[name], f"C{i}") for i, name in enumerate(group)])
    return fig


# Where a dt label goes beside its point, in points, most wanted first: the
# first point of a curve (fast, coarse) sits at its upper left end, the last
# (slow, fine) at its lower right, so each looks away from its curve first.
FIRST_END = ((-4, 4, "right", "bottom"), (0, 6, "center", "bottom"), (-6, 0, "right", "center"),
             (4, 4, "left", "bottom"), (-4, -4, "right", "top"), (0, -6, "center", "top"),
             (6, 0, "left", "center"), (4, -4, "left", "top"))
TURNED = {"left": "right", "right": "left", "top": "bottom", "bottom": "top", "center": "center"}
LAST_END = tuple((-dx, -dy, TURNED[ha], TURNED[va]) for dx, dy, ha, va in FIRST_END)  # the same, half a turn round


def label_ends(fig, ax, curves):
    """Each curve's dt at its two ends, in its colour, each where it covers
    neither a label already placed nor a point of the panel's curves and
    stays inside the panel (the legend is outside it); a label with no such
    place is left out (every point's dt is in the table under the plot).
    Labelling every point put a dozen curves' labels on top of each other."""
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    taken = []
    for pts, _ in curves:  # every marker, as a box of its size (4 points)
        for x, y in ax.transData.transform([(p[0], p[3]) for p in pts]):
            taken.append(Bbox.from_extents(x - 3, y - 3, x + 3, y + 3))
    for pts, colour in curves:
        ends = [(pts[0], FIRST_END)] + ([(pts[-1], LAST_END)] if len(pts) > 1 else [])
        for p, places in ends:
            for dx, dy, ha, va in places:
                text = ax.annotate(f"{p[4]:.2g} s", (p[0], p[3]), xytext=(dx, dy), textcoords="offset points",
                                   fontsize=7, color=colour, ha=ha, va=va, zorder=5)
                box = text.get_window_extent(renderer)
                if inside.contains(box.x0, box.y0) and inside.contains(box.x1, box.y1) \
                        and not any(box.overlaps(b) for b in taken):
                    taken.append(box)
                    break
                text.remove()


def fit_slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((x - mx) ** 2 for x in lx)
    return sum((x - mx) * (y - my) for x, y in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


# The Markdown the report writes inside its text (paragraphs and cells, the
# same strings go to both pages): code spans, **strong**, *emphasis* (an
# asterisk between word characters, as in a product, is left alone) and
# [links](url). Nothing else is read as Markdown.
CODE_SPAN = re.compile(r"`([^`]+)`")
LINK = re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)")
STRONG = re.compile(r"\*\*(?=\S)(.+?)(?<=\S)\*\*")
EMPHASIS = re.compile(r"(?<![\w*])\*(?=[^\s*])(.+?)(?<=[^\s*])\*(?![\w*])")


def inline_html(text):
    """Text holding the Markdown above as escaped HTML. Code spans are cut
    out first, so the | and * of a case id inside one stay literal."""
    parts = CODE_SPAN.split(str(text))
    out = []
    for k, part in enumerate(parts):
        if k % 2:  # split puts every code span's content at an odd index
            out.append(f"<code>{html.escape(part)}</code>")
            continue
        part = LINK.sub(r'<a href="\2">\1</a>', html.escape(part))
        out.append(EMPHASIS.sub(r"<em>\1</em>", STRONG.sub(r"<strong>\1</strong>", part)))
    return "".join(out)


LONG_WORD = re.compile(r"[^\s<>]{16,}(?=[^<>]*(?:<|$))")  # outside a tag: the next bracket after it opens one


def cell_html(x):
    """A table cell as HTML, a long word (core/symplectic_euler_x_first, a
    case id) given a line-break opportunity after each of its _, / and |:
    a table is as wide as its columns' longest unbreakable words, and these
    pushed the stability table past the page's right edge."""
    return LONG_WORD.sub(lambda m: re.sub(r"([_/|])", r"\1<wbr>", m.group(0)), inline_html(x))


class Report:
    def __init__(self, out):
        self.out = out
        self.md, self.html = [], []
        self.files = {}

    def heading(self, text, level=2):
        self.md.append("#" * level + " " + text + "\n")
        self.html.append(f"<h{level}>{inline_html(text)}</h{level}>")

    def para(self, text):
        self.md.append(text + "\n")
        self.html.append(f"<p>{inline_html(text)}</p>")

    def table(self, header, rows):
        if not rows:
            self.para("(none)")
            return
        self.md.append("| " + " | ".join(h.replace("|", "\\|") for h in header) + " |")
        self.md.append("|" + "---|" * len(header))
        for r in rows:
            self.md.append("| " + " | ".join(str(x).replace("|", "\\|") for x in r) + " |")  # case ids hold |
        self.md.append("")
        cells = "".join(f"<th>{inline_html(h)}</th>" for h in header)
        body = "".join("<tr>" + "".join(f"<td>{cell_html(x)}</td>" for x in r) + "</tr>" for r in rows)
        self.html.append(f"<table><tr>{cells}</tr>{body}</table>")

    def figure(self, fig, name, caption):
        for ext in ("png", "svg"):
            fd, tmp = tempfile.mkstemp(dir=self.out, suffix="." + ext)
            os.close(fd)
            fig.savefig(tmp, dpi=110, bbox_inches="tight")
            self.files[f"{name}.{ext}"] = tmp
        plt.close(fig)
        self.md.append(f"![{caption}]({name}.png)\n")
        with open(self.files[f"{name}.png"], "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        self.html.append(f'<figure><img src="data:image/png;base64,{data}" alt="{html.escape(caption)}">'
                         f"<figcaption>{inline_html(caption)}</figcaption></figure>")

    def write(self, title):
        def put(name, text):
            fd, tmp = tempfile.mkstemp(dir=self.out, suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            self.files[name] = tmp

        put("README.md", "\n".join(self.md) + "\n")
        # "monospace,monospace": a lone "monospace" shrinks code to the browser's 13 px monospace default
        style = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em}"
                 "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.2em .5em}"
                 "code{font-family:monospace,monospace;font-size:.9em;background:#f2f2f2;padding:0 .15em}"
                 "img{max-width:100%}figure{margin:1em 0}")
        put("index.html", "<!doctype html><html lang='en'><head><meta charset='utf-8'><title>" + html.escape(title)
            + f"</title><style>{style}</style></head><body>" + "\n".join(self.html) + "</body></html>\n")
        for name, tmp in self.files.items():  # every file appears whole or not at all
            os.replace(tmp, os.path.join(self.out, name))
        self.files.clear()

    def discard(self):
        """Remove the temporaries of a report that failed part-way."""
        for tmp in self.files.values():
            if os.path.exists(tmp):
                os.remove(tmp)
        self.files.clear()


def extreme_detail(c):
    """The detail column: the reason, and the digits an offset cost."""
    text = c.get("status_detail", "")
    if c.get("digits_lost") is not None:
        lost = f"{c['digits_lost']:.1f} digits lost against the origin ({c['baseline_max_pos']:.2e} m there)"
        text = f"{text}; {lost}" if text else lost
    return text


def extreme_reference(members):
    """What the group's errors are measured against, said once: the closed
    form, the converged reference (and its check), or why there is none."""
    refs = sorted({c.get("reference", "") for c in members if c.get("status") == "ok" and c.get("reference")})
    if not refs:
        return ""
    ref = refs[0]
    if ref.startswith("none"):
        why = ref.split(":", 1)[1].strip() if ":" in ref else ""
        return f"No reference{': ' + why if why else ''}."
    kind, _, rest = ref.partition(":")
    what = "the converged reference" if kind == "converged" else f"the {kind}"
    check = next((c.get("reference_check") for c in members if c.get("reference_check")), None)
    if check and not check.startswith("not checked"):
        check = f"checked by {check}"
    return f"Errors against {what} ({rest.strip()})" + (f"; {check}." if check else ".")


def extreme_summary(members):
    """One sentence on what the case showed, from its outcomes."""
    by = defaultdict(list)
    for c in members:
        by[c["status"]].append(c)
    several_dt = len({c.get("dt") for c in members}) > 1

    def named(c):  # the table's label, with the step when the group has several
        return f"{label(c)} at {c['dt']:.3g} s" if several_dt and "dt" in c else label(c)
    parts = []
    if by.get("ok"):
        ok = by["ok"]
        errors = [c for c in ok if c.get("max_pos") is not None]
        part = f"{len(ok)} of {len(members)} ran to the end"
        if errors:
            best = min(errors, key=lambda c: c["max_pos"])
            worst = max(errors, key=lambda c: c["max_pos"])
            part += (f" (error from {best['max_pos']:.1e} m, {named(best)}, to {worst['max_pos']:.1e} m, "
                     f"{named(worst)})")
        finals = [c for c in ok if c.get("final_x")]
        if not errors and finals:
            # no closed form: where the runs ended, on the axis they disagree most
            axis = max(range(len(finals[0]["final_x"])),
                       key=lambda d: max(c["final_x"][d] for c in finals) - min(c["final_x"][d] for c in finals))
            lo = min(finals, key=lambda c: c["final_x"][axis])
            hi = max(finals, key=lambda c: c["final_x"][axis])
            name = "xyz"[axis]
            if hi["final_x"][axis] - lo["final_x"][axis] > 1e-9 * max(1.0, abs(hi["final_x"][axis])):
                part += (f"; final {name} from {lo['final_x'][axis]:.4g} m ({named(lo)}) to "
                         f"{hi['final_x'][axis]:.4g} m ({named(hi)})")
            else:
                part += "; every one ends at (" + ", ".join(f"{x:.6g}" for x in lo["final_x"]) + ") m"
        parts.append(part)
    for status in ("diverged", "unstable", "failed"):
        if by.get(status):
            first = min(by[status], key=lambda c: c.get("steps_taken", 0))
            names = ", ".join(sorted(named(c) for c in by[status]))
            parts.append(f"{len(by[status])} {status} ({names}; the first at step {first.get('steps_taken', '?')})")
    if by.get("rejected"):
        parts.append(f"{len(by['rejected'])} rejected ({', '.join(sorted(named(c) for c in by['rejected']))})")
    for status in ("crashed", "timeout"):
        if by.get(status):
            parts.append(f"{len(by[status])} {status}")
    digits = [c["digits_lost"] for c in members if c.get("digits_lost") is not None]
    if digits:
        parts.append(f"the offset cost {min(digits):.1f} to {max(digits):.1f} digits")
    return "Outcome: " + "; ".join(parts) + "."


def sci(x, digits=3):
    """A measure's cell: the number, or a dash where it does not apply."""
    return "—" if x is None else f"{x:.{digits}e}"


def middle_dt(cs):
    """The cases of `cs` at the middle dt of their sweep, by engine/method, and that dt."""
    dts = sorted({c["dt"] for c in cs})
    middle = dts[len(dts) // 2]
    return sorted((c for c in cs if c["dt"] == middle), key=label), middle


def time_series_figure(r, scene, chosen, dt, t_key, y_key, ylabel, name, caption, linthresh=1e-8):
    """One quantity against time, a curve per case of `chosen` (one dt), in
    the panels of panel_figure, on a symmetric log scale linear within
    linthresh of 0."""
    series = {label(c): (c[t_key], c[y_key]) for c in chosen}
    fig, grid = panel_figure(list(series))
    for group, ax in grid:
        grey_others(ax, series, group, "plot")
        for i, engine in enumerate(group):
            ax.plot(*series[engine], style(engine), markersize=3, color=f"C{i}", label=engine)
        ax.set_yscale("symlog", linthresh=linthresh)
    finish_panels(fig, grid, f"{scene}, dt = {dt:.3g} s", "t (s)", ylabel, "grey: the curves of the other panels")
    r.figure(fig, f"{name}_{scene}", f"{scene}: {caption} at dt = {dt:.3g} s")


def render_rigid_series(r, rigid):
    """The angular momentum a scene conserves and its joints' gap, against
    time, per engine/method at the middle dt (the energy has its own section)."""
    momentum = [c for c in rigid if c.get("momentum_rel")]
    gaps = [c for c in rigid if c.get("joint_gap_series")]
    if not momentum and not gaps:
        return
    r.heading("Invariants and joints against time", 3)
    r.para("From the same extra run as the energy (41 samples), at the middle dt of each scene's sweep: the "
           "conserved angular momentum — free bodies the magnitude of their spin, |L|/|L₀| − 1; a top on a ball "
           "joint its component along gravity about the pivot, (L_g − L_g0)/|L₀| — and the largest gap of a "
           "joint's anchor between its two bodies (m). A solver that keeps a maximal-coordinate chain together "
           "by Baumgarte or a soft step shows a gap that grows and settles; reduced coordinates stay at "
           "round-off.")
    for scene in sorted({c["scene"] for c in momentum}):
        chosen, dt = middle_dt([c for c in momentum if c["scene"] == scene])
        time_series_figure(r, scene, chosen, dt, "body_t", "momentum_rel", "conserved L: relative change",
                           "momentum", "angular momentum against time", linthresh=1e-12)
    for scene in sorted({c["scene"] for c in gaps}):
        chosen, dt = middle_dt([c for c in gaps if c["scene"] == scene])
        time_series_figure(r, scene, chosen, dt, "body_t", "joint_gap_series", "largest anchor gap (m)",
                           "joints", "joint gap against time", linthresh=1e-12)


def render_rigid(r, cases):
    """The rigid-body section: per scene the invariants, the joints and the
    orientation against the closed form; the flip of the tumbling box."""
    rigid = [c for c in cases if c.get("kind") == "accuracy" and c.get("status") == "ok"
             and isinstance(c.get("rigid"), dict)]
    if not rigid:
        return
    r.heading("Rigid bodies")
    r.para("Each body is followed by its centre of mass and the tips of its three axes at 1 m, so the position "
           "error (against the closed form or the jointed reference, as above) is metres and, at the tips, "
           "radians of orientation; beside it the measures of rotation and "
           "joints, over the run's samples: the largest orientation error against the closed form (the angle of "
           "q_ref⁻¹ q), the energy drift |E − E₀| over the scene's energy scale (E₀ for a free body; for a chain "
           "released at rest the energy gravity's fall over the scene can exchange), the drift of the spin "
           "angular momentum |L| and the turn of its direction (free bodies: both conserved), the drift of a "
           "top's angular momentum about its pivot along gravity (L_g, over |L₀|), and the largest "
           "gap of a joint's anchor between its two bodies and angle between a hinge's two axes. Reduced "
           "coordinates (MuJoCo, Simbody, btMultiBody, PhysX articulations, Rapier multibody joints) keep the "
           "joints by construction; maximal ones (ODE, Bullet, Jolt, PhysX and Rapier joints, the 2-D engines) "
           "drift by their solvers. An invariant alone does not judge a rotation: without the gyroscopic term "
           "E and |L| stay exact while L turns and the box never flips.")
    for scene in sorted({c["scene"] for c in rigid}):
        members = sorted((c for c in rigid if c["scene"] == scene), key=lambda c: (label(c), -c["dt"]))
        joints = any(c["rigid"].get("joint_gap") is not None for c in members)
        free = any(c["rigid"].get("momentum_drift") is not None for c in members)
        axial = any(c["rigid"].get("axial_momentum_drift") is not None for c in members)
        header = ["engine/method", "dt (s)", "status", "error (m)", "orientation error (rad)", "energy drift"]
        header += ["|L| drift", "L turned (rad)"] if free else []
        header += ["L_g drift"] if axial else []
        header += ["joint gap (m)", "hinge axis (rad)"] if joints else []
        rows = []
        for c in members:
            m = c["rigid"]
            row = [label(c), f"{c['dt']:.3g}", c["status"], sci(c.get("max_pos")), sci(m.get("orientation_error")),
                   sci(m.get("energy_drift"))]
            row += [sci(m.get("momentum_drift")), sci(m.get("momentum_angle"))] if free else []
            row += [sci(m.get("axial_momentum_drift"))] if axial else []
            row += [sci(m.get("joint_gap")), sci(m.get("joint_axis_angle"))] if joints else []
            rows.append(row)
        r.para(f"**{scene}** — reference: {members[0].get('reference', 'none')}")
        r.table(header, rows)
    render_rigid_series(r, rigid)
    flips = [c for c in rigid if c["rigid"].get("reference_flip") is not None]
    if flips:
        r.heading("The intermediate-axis flip", 3)
        r.para("A box spun near its middle axis turns over (the tennis-racket theorem); the closed form says when "
               "its angular velocity about that axis first changes sign. A method without the gyroscopic term "
               "never flips; an engine that caps angular speed or damps it flips late or not at all. The time is "
               "read every 16 steps and interpolated between them.")
        r.table(["scene", "engine/method", "dt (s)", "first flip (s)", "closed form (s)", "error (s)"],
                [[c["scene"], label(c), f"{c['dt']:.3g}",
                  "never" if c["rigid"].get("first_flip") is None else f"{c['rigid']['first_flip']:.4f}",
                  f"{c['rigid']['reference_flip']:.4f}",
                  "—" if c["rigid"].get("first_flip") is None
                  else f"{c['rigid']['first_flip'] - c['rigid']['reference_flip']:+.2e}"]
                 for c in sorted(flips, key=lambda c: (c["scene"], label(c), -c["dt"]))])


def main():
    parser = argparse.ArgumentParser(prog="stepbench report", description=__doc__.split("\n\n")[0])
    parser.add_argument("results", nargs="+", help="results files from stepbench run")
    parser.add_argument("-o", "--out", required=True, help="output directory")
    args = parser.parse_args()
    machines, cases = load(args.results)
    os.makedirs(args.out, exist_ok=True)
    r = Report(args.out)
    try:
        render(r, machines, cases, args.out)
    except BaseException:
        r.discard()
        raise


def render(r, machines, cases, out):
    """Every section of the report, in reading order."""
    suite = machines[0].get("suite", "?") if machines else "?"
    r.heading(f"stepbench report: suite {suite}", 1)
    several = len({m["_machine"] for m in machines}) > 1  # then every table of times names the machine
    render_verdict(r, cases, label, limit_cell, several)

    r.heading("Machine")
    if several:
        r.para(f"**These results come from {len({m['_machine'] for m in machines})} machines** (shards run on "
               "different hosts, or a run resumed elsewhere): timings of different machines are not comparable, so "
               "every table of times below names each case's machine, and a verdict cell whose case ran on another "
               "machine than the fastest of its row is marked † (a comparison across machines).")
    r.table((["machine"] if several else []) + ["cpu", "cores", "memory (GiB)", "compiler", "kernel", "commit", "date"],
            [([m["_machine"]] if several else []) +
             [m.get("cpu"), m.get("cores"), f"{m.get('memory_bytes', 0) / 2**30:.1f}", m.get("compiler"),
              m.get("kernel"), m.get("commit", "")[:12], m.get("date")] for m in machines])
    jobs = sorted({m.get("jobs", 1) for m in machines})
    if jobs != [1]:
        r.para(f"Cases ran {' or '.join(str(n) for n in jobs)} at a time (`--jobs`): their timings shared the "
               "machine's cores and are noisier than one-at-a-time runs.")
    else:
        r.para("Cases ran one at a time (`--jobs 1`), each in its own worker process.")
    engines = {e["name"]: e for m in machines for e in m.get("engines", [])}
    r.table(["engine", "version", "precision"], [[e["name"], e["version"], e["precision"]] for e in engines.values()])
    ok = [c for c in cases if c.get("status") == "ok" or c.get("kind") == "stability" and c.get("status") == "ok"]

    # accuracy: error against run time
    acc = defaultdict(lambda: defaultdict(list))
    for c in cases:
        if c.get("kind") == "accuracy" and c.get("status") == "ok" and c.get("max_pos") is not None:
            acc[c["scene"]][label(c)].append((*timing_ms(c, "wall_ns"), c["max_pos"], c["dt"]))
    if acc:
        r.heading("Error against run time")
        r.para("Max position error against the scene's reference (its closed form, or where it has none the "
               "core's rk4 at a step that halving changes by less than 1e-10 of the scene size; the table below "
               "says which), against the wall time of the stepping loop, one curve per engine/method traced by "
               "dt, its two ends labelled with their dt where a label has room (the table below gives every "
               "point's); the Pareto front of all engines (no other point both faster and more accurate) is the "
               f"dashed line. A scene with more than {PANEL_CURVES} curves is drawn in panels of a few engines "
               "each, on shared axes, every panel with the whole front and the other panels' curves in grey. "
               + timing_note([c for c in cases if c.get("kind") == "accuracy" and c.get("status") == "ok"]))
        references, checks = {}, {}
        for c in cases:
            if c.get("kind") == "accuracy" and c.get("reference"):
                have = references.get(c["scene"])
                if have is None or have.startswith("none") and not c["reference"].startswith("none"):
                    references[c["scene"]] = c["reference"]
                if c.get("reference_check"):
                    checks[c["scene"]] = c["reference_check"]
        r.para("A converged reference is the core's own rk4; Simbody, whose force elements and integrators "
               "nobody here wrote, computes the same scene with its RungeKuttaMerson integrator under error "
               "control, and the last column says how far it lies from the reference. The core has no joints, so "
               "a jointed scene without a closed form takes Simbody itself as its reference (reduced coordinates, "
               "accuracy 1e-12), checked by MuJoCo's rk4 at a step of 1e-4 s or less; a chaotic scene is compared "
               "only up to its horizon, the last table time before which the two agree within 1e-9 of the scene "
               "size.")
        r.table(["scene", "reference", "independent check"],
                [[scene, ref, checks.get(scene, "—" if ref.startswith(("none", "closed")) else "not checked")]
                 for scene, ref in sorted(references.items())])
        for scene, curves in sorted(acc.items()):
            r.figure(accuracy_figure(scene, curves), f"accuracy_{scene}", f"{scene}: error against run time")
        r.table(["scene", "engine/method", "dt (s)", "max error (m)", "wall (ms)", "spread (ms)", "repeats"]
                + (["machine"] if several else []),
                [[c["scene"], label(c), f"{c['dt']:.3g}", f"{c['max_pos']:.3e}", f"{timing_ms(c, 'wall_ns')[0]:.3f}",
                  "{1:.3f}–{2:.3f}".format(*timing_ms(c, "wall_ns")), repeats_cell(c)]
                 + ([c.get("_machine") or "?"] if several else [])
                 for c in sorted((c for c in cases if c.get("kind") == "accuracy" and c.get("status") == "ok"
                                  and c.get("max_pos") is not None),
                                 key=lambda c: (c["scene"], label(c), -c["dt"]))])

    # energy against time (conservative scenes)
    energy = defaultdict(list)
    for c in cases:
        if c.get("kind") == "accuracy" and c.get("status") == "ok" and c.get("energy_rel"):
            energy[c["scene"]].append(c)
    if energy:
        r.heading("Energy against time")
        r.para("Relative energy error (E(t) − E₀)/|E₀| of each engine/method on the scenes that conserve energy, "
               "at one dt per scene (the middle of the sweep), from an extra untimed run sampled at 41 points. "
               "Symplectic Euler and Verlet keep it bounded and oscillating; implicit midpoint conserves this "
               "quadratic energy to round-off; RK4 and BDF2 lose it slowly, backward Euler fast; forward Euler "
               "gains it.")
        rows = []
        for scene, cs in sorted(energy.items()):
            chosen, middle = middle_dt(cs)
            rows += [[scene, label(c), f"{c['dt']:.3g}", f"{max(abs(x) for x in c['energy_rel']):.3e}",
                      f"{c['energy_rel'][-1]:.3e}"] for c in chosen]
            time_series_figure(r, scene, chosen, middle, "energy_t", "energy_rel", "(E − E₀)/|E₀|", "energy",
                               "energy against time")
        r.table(["scene", "engine/method", "dt (s)", "max |E − E₀|/|E₀|", "at the end"], rows)

    render_rigid(r, cases)
    render_contact(r, cases, label, sci, plt, fit_slope)

    # convergence
    conv = [c for c in cases if c.get("kind") == "convergence" and c.get("status") == "ok"]
    if conv:
        r.heading("Convergence")
        by_scene = defaultdict(list)
        for c in conv:
            by_scene[c["scene"]].append(c)
        for scene, cs in sorted(by_scene.items()):
            series, tags = {}, {}
            for c in sorted(cs, key=label):
                pts = [(h, e) for h, e in zip(c["dt"], c["max_pos"]) if e is not None and e > 0]
                order = c.get("measured_order")
                tags[label(c)] = (f"{label(c)} (order {order:.2f})" if order is not None
                                  else f"{label(c)} (exact)" if c.get("exact") else label(c))
                if pts:
                    series[label(c)] = ([p[0] for p in pts], [p[1] for p in pts])
            fig, grid = panel_figure(list(series))
            for group, ax in grid:
                grey_others(ax, series, group, "loglog")
                for i, name in enumerate(group):
                    ax.loglog(*series[name], style(name), markersize=3, label=tags[name], color=f"C{i}")
            finish_panels(fig, grid, scene, "dt (s)", "max position error (m)", "grey: the curves of the other panels")
            r.figure(fig, f"convergence_{scene}", f"{scene}: error against dt")
        r.table(["scene", "engine/method", "measured order", "theoretical order", "fit range dt (s)"],
                [[c["scene"], label(c),
                  f"{c['measured_order']:.3f}" if c.get("measured_order") is not None else ("exact" if c.get("exact") else "—"),
                  c.get("theoretical_order", "—"),
                  f"{c['dt'][c['fit_first']]:.3g} … {c['dt'][c['fit_first'] + c['fit_count'] - 1]:.3g}" if c.get("fit_count") else "—"]
                 for c in sorted(conv, key=lambda c: (c["scene"], label(c)))])

    # stability
    stab = [c for c in cases if c.get("kind") == "stability" and c.get("status") == "ok"]
    if stab:
        r.heading("Stability limits")
        r.para("The largest dt for which a run stays bounded (finite, and within 10 × the scene size of the closed "
               "form or the converged reference), over the scene's duration or 2000 steps, whichever is longer, "
               "and stable: the same run from a start moved by 1e-9 of the scene size (1e-4 in float, where "
               "1e-9 is below an ulp) neither drifts a million-fold away (to 1e-3 of the scene size; a "
               "thousand-fold in float), nor grows from the first third of the run to the last by more than "
               "1.5× beyond the scene's own growth over the same times (the closed form of the perturbed "
               "scene, or the converged reference over the scene's duration) — the test that catches a slow "
               "growth a nonlinearity caps long before a million-fold. Where the scene's own motion grows a "
               "perturbation (a chaotic swing) the growth-rate test is off, and where its converged rk4 run "
               "fails the million-fold test too (the folding cloth) the bound alone decides; the criterion "
               "says which. Bracketed by halving and bisected to 1 %. \"capped\": the largest dt the bound "
               "alone would have accepted, and how far its perturbation grew; \"growth a step\": the "
               "perturbation's growth factor a step at the limit and just past it, beside the scene's own.")
        r.para("Theory is the limit of the scene's damped linearisation at its initial state, "
               "x'' = −M⁻¹K x − M⁻¹C x' (K = −∂F/∂x, C = −∂F/∂v: spring damping along the links and drag): "
               "for an explicit stepper the largest dt at which its own one-step map on that linear system "
               "has spectral radius ≤ 1 (for Runge–Kutta methods, |R(dt λ)| ≤ 1 for every eigenvalue λ, "
               "which tells a weakly unstable method — no limit — from a stable one); implicit steppers are "
               "A-stable. Coordinates the motion never leaves (every particle on one plane at rest, no "
               "gravity across it) are left out; above 64 coordinates the top mode of M⁻¹K stands for the "
               "scene, with its damping from the Rayleigh quotient of C. An engine's method has the theory "
               "of the core stepper it integrates with, shown to round-off by its adapter's tests and named "
               "in the basis (Bullet's, ODE's and Box2D's `forces`: symplectic Euler; Chipmunk: symplectic "
               "Euler with positions first; MuJoCo's Euler and RK4; Simbody's SemiExplicitEuler, "
               "ExplicitEuler and RungeKutta2); a method no core stepper matches has none. A measured limit "
               "above the theory is a run whose growth was too slow to leave the bound in the run's length, "
               "or was capped by a nonlinearity (a spring swinging through its anchor, an engine's "
               "translation cap).")
        r.table(["scene", "engine/method", "largest stable dt (s)", "first unstable dt (s)", "theory (s)",
                 "measured / theory", "capped", "growth a step: at the limit / past it", "theory basis",
                 "criterion"],
                [[c["scene"], label(c), limit_cell(c),
                  f"{c['unbounded_dt']:.4g}" if c.get("unbounded_dt") else "—", theory_cell(c),
                  ratio_cell(c) + (f" ({limit_note(c)})" if limit_note(c) else ""),
                  capped_cell(c), growth_cell(c),
                  c.get("theory_basis", ""),
                  c.get("criterion", "") + (f"; steps failed at larger dt (first {c['step_failure']})" if c.get("step_failure") else "")]
                 for c in sorted(stab, key=lambda c: (c["scene"], label(c)))])

    # stability against stiffness
    stiff = [c for c in cases if c.get("kind") == "stiffness" and c.get("status") == "ok"]
    if stiff:
        r.heading("Stability against stiffness")
        r.para("The largest stable dt as every spring's k sweeps over decades (dt_max where none was found up "
               "to it, drawn as an open marker); dashed: the damped linear theory of the same method, as in "
               "the table above.")
        by_scene = defaultdict(lambda: defaultdict(list))
        for c in stiff:
            by_scene[c["scene"]][label(c)].append(c)
        for scene, curves in sorted(by_scene.items()):
            fig, ax = plt.subplots(figsize=(7, 4.5))
            for i, (name, cs) in enumerate(sorted(curves.items())):
                cs.sort(key=lambda c: c["k"])
                colour = COLOURS(i % 20)
                found = [(c["k"], c["limit_dt"]) for c in cs if c.get("limit_dt")]
                above = [(c["k"], c["bounded_at"]) for c in cs if not c.get("limit_dt") and c.get("bounded_at")]
                if found:
                    ax.loglog([p[0] for p in found], [p[1] for p in found], style(name), markersize=4,
                              color=colour, label=name)
                if above:
                    ax.loglog([p[0] for p in above], [p[1] for p in above], style(name)[0], markersize=6,
                              color=colour, markerfacecolor="none",
                              label=f"{name} (stable at every dt tried)" if not found else None)
                theory = [(c["k"], c["theory_dt"]) for c in cs if c.get("theory_dt")]
                if theory:
                    ax.loglog([p[0] for p in theory], [p[1] for p in theory], "--", linewidth=1, color=colour)
            ax.set_xlabel("spring stiffness k (N/m)")
            ax.set_ylabel("largest stable dt (s)")
            ax.set_title(scene)
            ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
            r.figure(fig, f"stiffness_{scene}", f"{scene}: stability limit against stiffness")
        r.table(["scene", "engine/method", "k (N/m)", "largest stable dt (s)", "theory (s)", "measured / theory"],
                [[c["scene"], label(c), f"{c['k']:.4g}", limit_cell(c), theory_cell(c), ratio_cell(c)]
                 for c in sorted(stiff, key=lambda c: (c["scene"], label(c), c["k"]))])

    # pairs
    pairs = defaultdict(list)
    for c in cases:
        if c.get("kind") == "pairs" and c.get("status") == "ok":
            pairs[f"{label(c)} ({c['dim']}-D)"].append((c["n"], timing_ms(c, "build_ns", "query_ns"), c))
    if pairs:
        r.heading("Pair queries")
        r.para("Build + query time of each pair method on a uniform sphere cloud against n. "
               + timing_note([c for c in cases if c.get("kind") == "pairs" and c.get("status") == "ok"]))
        fig, ax = plt.subplots(figsize=(7, 4.5))
        rows = []
        for i, (name, pts) in enumerate(sorted(pairs.items())):
            pts.sort(key=lambda p: p[0])
            slope = fit_slope([p[0] for p in pts], [p[1][0] for p in pts]) if len(pts) > 1 else float("nan")
            ax.errorbar([p[0] for p in pts], [p[1][0] for p in pts],
                        yerr=[[p[1][0] - p[1][1] for p in pts], [p[1][2] - p[1][0] for p in pts]], fmt=style(name),
                        markersize=4, color=COLOURS(i % 20), elinewidth=0.8, capsize=2,
                        label=f"{name}, exponent {slope:.2f}" if not math.isnan(slope) else name)
            for n, (ms, fastest, slowest), c in pts:
                rows.append([name, n, f"{c['build_ns'] / 1e6:.3f}", f"{c['query_ns'] / 1e6:.3f}",
                             f"{fastest:.3f}–{slowest:.3f}", repeats_cell(c), c["pairs"],
                             f"{slope:.2f}" if not math.isnan(slope) else "—"]
                            + ([c.get("_machine") or "?"] if several else []))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("spheres n")
        ax.set_ylabel("build + query (ms)")
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
        r.figure(fig, "pairs", "pair-query time against n")
        r.table(["engine/method", "n", "build (ms)", "query (ms)", "build + query spread (ms)", "repeats", "pairs",
                 "fitted exponent"] + (["machine"] if several else []), rows)

    # determinism: two runs in two fresh processes, compared bit for bit
    determinism = [c for c in cases if c.get("kind") == "determinism" and c.get("status") == "ok"]
    if determinism:
        r.heading("Determinism")
        differing = [c for c in determinism if not c.get("deterministic")]
        r.para("Each engine/method ran the scene twice, each run in a fresh process (an exec of "
               "`stepbench simulate` loading that engine alone, so address-space layout, allocator state and "
               "the clock may differ), and the two final states were compared bit for bit: their FNV-1a hash "
               "and every coordinate. "
               + (f"**{len(differing)} of {len(determinism)} are not deterministic:** "
                  + ", ".join(f"{label(c)} on {c['scene']}" for c in differing) + "."
                  if differing else f"All {len(determinism)} gave bit-identical final states."))
        r.table(["engine/method", "scene", "dt (s)", "deterministic", "final-state hash", "differing coordinates",
                 "max difference"],
                [[label(c), c["scene"], f"{c['dt']:.3g}", "yes" if c.get("deterministic") else "**no**",
                  " / ".join(sorted(set(c.get("state_hashes", [])))), c.get("differing_coordinates", 0),
                  f"{c.get('max_difference', 0):.3g}" + (f" ({c['determinism_detail']})"
                                                        if c.get("determinism_detail") else "")]
                 for c in sorted(determinism, key=lambda c: (bool(c.get("deterministic")), c["scene"], label(c)))])

    # extreme cases: every outcome is a result
    extreme = [c for c in cases if c.get("kind") == "extreme"]
    if extreme:
        r.heading("Extreme cases")
        r.para("Each stiff or extreme case on every engine/method that can express it, run once: `ok` with its "
               "error against the closed form where the scene has one, else against the converged rk4 reference "
               "(checked by Simbody) where one can be had, else \"no reference\" and why — with the largest "
               "displacement from the start and the final position either way; `diverged` or `unstable` at the "
               "step it happened; `rejected` with the reason the engine or the harness refused it. Every run "
               "has one bound: within 10 × the scene size of the closed form or the converged reference, and "
               "without either every particle within 10 × the scene's free-flight size (the extent of x₀ + v₀t "
               "+ gt²/2 over the run) of its start — a particle thrown to 1e25 m is `unstable`, not `ok`.")
        groups = defaultdict(list)
        for c in extreme:
            groups[(c.get("shows", ""), c["scene"])].append(c)
        for (shows, scene), members in sorted(groups.items(), key=lambda kv: kv[0][1]):
            r.para(f"**{scene}** — {shows}. {extreme_summary(members)} {extreme_reference(members)}")
            r.table(["engine/method", "dt (s)", "outcome", "max error (m)", "max displacement (m)", "final position",
                     "detail"],
                    [[label(c), f"{c['dt']:.3g}" if "dt" in c else "—", c["status"],
                      f"{c['max_pos']:.3e}" if c.get("max_pos") is not None
                      else "no reference" if str(c.get("reference", "")).startswith("none") and c["status"] == "ok"
                      else "—",
                      # a run that ended before its first sample after the start has none to show
                      f"{c['max_displacement']:.3e}" if c.get("max_displacement") is not None
                      and (c["status"] == "ok" or c["max_displacement"] > 0) else "—",
                      ", ".join(f"{x:.6g}" for x in c["final_x"]) if c.get("final_x") else "—",
                      extreme_detail(c)]
                     for c in sorted(members, key=lambda c: (label(c), -c.get("dt", 0)))])

    # problems (an extreme case's diverging is its result, not a problem)
    r.heading("Skipped, crashed, timed-out, failed, diverged and unstable cases")
    r.table(["case", "status", "reason"],
            [[c["case"], c["status"], c.get("status_detail", "")] for c in sorted(cases, key=lambda c: c["case"])
             if c.get("status") in PROBLEMS and c.get("status") != "rejected"
             or c.get("status") in ("diverged", "unstable") and c.get("kind") != "extreme"])
    r.write(f"stepbench report: {suite}")
    print(f"stepbench report: {len(cases)} cases ({len(ok)} ok) -> {out}/README.md, {out}/index.html")


if __name__ == "__main__":
    main()

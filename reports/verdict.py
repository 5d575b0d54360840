"""The verdict at the top of a report: per scene and error tolerance, which
engine/method reaches the tolerance fastest, and the fastest of each
engine, with the stability limit beside it.

Only measured points count: a point reaches a tolerance when its measured
max error is within it, and its time is its measured median; nothing is
interpolated between the dt values a suite ran. Every cell names its case
by a number listed under the scene's tables."""

TOLERANCES = (1e-2, 1e-4, 1e-6)  # of the scene size


def fastest(points):
    """The point with the least time, ties to the larger dt (fewer steps)."""
    return min(points, key=lambda c: (c["wall_ns"], -c["dt"])) if points else None


class Sources:
    """Numbers for the case ids the cells cite, in the order first cited."""

    def __init__(self):
        self.ids = []

    def cite(self, case):
        if case["case"] not in self.ids:
            self.ids.append(case["case"])
        return f"[{self.ids.index(case['case']) + 1}]"

    def line(self):
        return " · ".join(f"[{k + 1}] `{case_id}`" for k, case_id in enumerate(self.ids))


def render_verdict(r, cases, label, limit_cell, several_machines=False):
    """Writes the verdict section to the report `r`; `label` names a case's
    engine/method, `limit_cell` formats a stability case's limit. With
    results of several machines, a cell whose case ran on another machine
    than its row's fastest is marked † and every cell names its machine."""
    accuracy = [c for c in cases if c.get("kind") == "accuracy" and c.get("status") == "ok"
                and c.get("max_pos") is not None and c.get("scene_size") and c.get("wall_ns")]
    if not accuracy:
        return
    stability = {(c["scene"], label(c)): c for c in cases
                 if c.get("kind") == "stability" and c.get("status") == "ok"}
    r.heading("Verdict")
    r.para("Per scene and error tolerance (a fraction of the scene's size): the engine/method that reaches the "
           "tolerance fastest — measured max position error within it, least measured time of the stepping "
           "loop (the median of its repeats) — and, in the table under it, the fastest of each engine, from the "
           "accuracy cases below; nothing is interpolated between the steps the suite ran, so a method whose "
           "coarsest step already passes may be faster still at a larger one. *Stable to* is the largest stable "
           "dt the stability cases measured for it on the same scene. Each cell's number is its case, listed "
           "under the tables.")
    for scene in sorted({c["scene"] for c in accuracy}):
        render_scene(r, [c for c in accuracy if c["scene"] == scene], stability, label, limit_cell, several_machines)


def render_scene(r, points, stability, label, limit_cell, several_machines):
    """One scene's two tables: the fastest per tolerance, then each engine's
    fastest with the tolerances as columns. One table with a column per
    engine ran off the page at eleven engines; engines as rows keep both
    tables a few columns wide however many engines there are. Cases are
    numbered in reading order: the first table, then the second row by row."""
    scene, size = points[0]["scene"], points[0]["scene_size"]
    engines = sorted({c["engine"] for c in points})
    sources = Sources()
    passing = {t: [c for c in points if c["max_pos"] <= t * size] for t in TOLERANCES}
    winner = {t: fastest(passing[t]) for t in TOLERANCES}

    def where(c, best):
        """The case's machine, † when it is not the row's fastest's; nothing with one machine."""
        if not several_machines:
            return ""
        crossed = " †" if c.get("_machine") != best.get("_machine") else ""
        return f" ({c.get('_machine') or '?'}{crossed})"

    rows = []
    for tolerance in TOLERANCES:
        best = winner[tolerance]
        if best is None:
            closest = min(points, key=lambda c: c["max_pos"])
            rows.append([bound_cell(tolerance, size),
                         f"none (closest: {label(closest)}, {closest['max_pos']:.2g} m {sources.cite(closest)})",
                         "—", "—", "—"])
            continue
        limit = stability.get((scene, label(best)))
        rows.append([bound_cell(tolerance, size), f"{label(best)} {sources.cite(best)}{where(best, best)}",
                     f"{best['wall_ns'] / 1e6:.3g}", f"{best['dt']:.3g}",
                     limit_cell(limit) if limit else "not measured"])
    r.para(f"**{scene}** (scene size {size:.3g} m)")
    r.table(["tolerance", "fastest", "time (ms)", "dt (s)", "stable to (s)"], rows)

    per_engine = []
    for engine in engines:
        row = [engine]
        for tolerance in TOLERANCES:
            mine = fastest([c for c in passing[tolerance] if c["engine"] == engine])
            row.append(f"{label(mine).split('/', 1)[1]} {mine['wall_ns'] / 1e6:.3g} ms {sources.cite(mine)}"
                       f"{where(mine, winner[tolerance])}" if mine else "—")  # † against the first table's row
        per_engine.append(row)
    r.table(["fastest of each engine"] + [f"within {bound_cell(t, size)}" for t in TOLERANCES], per_engine)
    r.para("Cases: " + sources.line())


def bound_cell(tolerance, size):
    """A tolerance as a fraction of the scene size and in metres."""
    return f"{tolerance:g} ({tolerance * size:.2g} m)"

"""The report's contact section: friction on slopes against Coulomb's cone,
Newton's cradle against binary collisions, stacks that must stand or fall
(engine/method by dt), the cost of a step against the number of bodies, and
each engine's convergence to itself where no closed form exists.

The figures come from the records' `rigid.contact` block (the harness's
contact_measures.h) and the self_convergence kind; make_report.py passes in
its helpers so both draw alike."""

import math


def contact_cases(cases):
    """The accuracy cases that ran a body scene with contacts."""
    return [c for c in cases if c.get("kind") == "accuracy" and c.get("status") == "ok"
            and isinstance(c.get("rigid"), dict) and isinstance(c["rigid"].get("contact"), dict)]


def expected_to_fall(scene):
    """A stack scene named to fall (harmonic_stack_falls_*: its overhangs beyond balance)."""
    return "falls" in scene


def render_contact(r, cases, label, sci, plt, fit_slope):
    contact = contact_cases(cases)
    self_runs = [c for c in cases if c.get("kind") == "self_convergence" and c.get("status") == "ok"]
    limits = [c for c in cases if c.get("kind") == "stand_limit" and c.get("status") == "ok"]
    if not contact and not self_runs and not limits:
        return
    r.heading("Contact")
    r.para("Bodies against planes and each other, every surface with the scene's μ and e (so every engine's "
           "combine rule returns them). The closed-form scenes (the rolling and sliding ball, the box on a slope, "
           "the cradle) are in the error-against-time plots and the verdict above; here are what they say about "
           "the friction and the collisions, then the stacks, which have no closed form but a sharp outcome.")
    render_slopes(r, contact, label, sci)
    render_cradle(r, contact, label)
    render_stacks(r, contact, label)
    render_stand_limits(r, limits, label)
    render_cost(r, contact, label, plt, fit_slope)
    render_self_convergence(r, self_runs, label, sci)


def render_slopes(r, contact, label, sci):
    slopes = [c for c in contact if c["rigid"]["contact"].get("slide_acceleration") is not None
              and c["rigid"]["contact"].get("reference_acceleration") is not None]
    if not slopes:
        return
    r.heading("Friction on slopes", 3)
    r.para("A box or ball from rest on a slope: the acceleration its travel means, 2 d / t² along the plane, "
           "against the closed form's (a slide g (sin θ − μ cos θ), a roll (5/7) g sin θ, or 0 where friction "
           "holds the box), and the angle between its path and the fall line. Coulomb friction is a cone: a slope "
           "turned 45° about the vertical (`*_turned`) slides as the plain one does, straight down. A pyramid "
           "(two friction rows clamped apart along fixed axes) lets more friction act between its axes: the slide "
           "is slower and bends. Where friction should hold the box, what it still moves in the run is its "
           "creep.")
    rows = []
    for c in sorted(slopes, key=lambda c: (c["scene"], label(c), -c["dt"])):
        m = c["rigid"]["contact"]
        ref, got = m["reference_acceleration"], m["slide_acceleration"]
        held = ref == 0.0
        angle = m.get("path_angle")
        rows.append([c["scene"], label(c), f"{c['dt']:.3g}", f"{ref:.5g}", f"{got:.5g}",
                     "—" if held else f"{(got - ref) / ref:+.2e}",
                     "—" if angle is None or held else f"{math.degrees(angle):.2f}",
                     sci(m.get("creep")) if held else "—", sci(m.get("creep_speed")) if held else "—"])
    r.table(["scene", "engine/method", "dt (s)", "closed form (m/s²)", "measured (m/s²)", "relative error",
             "path off the fall line (°)", "creep (m)", "speed at the end (m/s)"], rows)


def render_cradle(r, contact, label):
    cradles = [c for c in contact if (c.get("reference") or "").startswith("closed form: Newton's cradle")]
    if not cradles:
        return
    r.heading("Newton's cradle", 3)
    r.para("Five equal balls in a row, the first striking at 1 m/s with e = 1: taken as binary collisions, each "
           "pair in turn swaps velocities, so the striker stops and the last ball leaves at 1 m/s (0, 0, 0, 0, 1). "
           "A solver that resolves every touching contact at once treats touching balls as one body and sends "
           "several off; one that drops the contact lets the striker pass through.")
    rows = []
    for c in sorted(cradles, key=lambda c: (c["scene"], label(c), -c["dt"])):
        ends = c["rigid"]["contact"].get("end_velocities") or []
        along = [v[0] for v in ends]
        closed = [0.0] * (len(along) - 1) + [1.0]
        off = max((abs(a - b) for a, b in zip(along, closed)), default=float("nan"))
        rows.append([c["scene"], label(c), f"{c['dt']:.3g}", ", ".join(f"{a:+.3f}" for a in along),
                     f"{off:.2e}"])
    r.table(["scene", "engine/method", "dt (s)", "outgoing velocities along the row (m/s)",
             "largest difference from (0, …, 0, 1)"], rows)


def render_stacks(r, contact, label):
    stacks = [c for c in contact if "stack" in c["scene"] or c["scene"].startswith("pyramid")]
    if not stacks:
        return
    r.heading("Stacks: stands or falls", 3)
    r.para("A stack stands when, at the end of its run, every body's centre is within its smallest half extent "
           "of where it started (a box that tips or slides off moves at least that much; settling into an "
           "engine's contact slop does not). The ten-box stack and the pyramids must stand; a harmonic stack "
           "(overhangs 1/(2i) of a block from the top, exactly balanced) scaled by 1 − ε must stand and by 1 + ε "
           "must fall (`*_falls_*`). Each cell: the outcome and the largest displacement (m); a wrong outcome "
           "is in bold.")
    for scene in sorted({c["scene"] for c in stacks}):
        members = [c for c in stacks if c["scene"] == scene]
        dts = sorted({c["dt"] for c in members}, reverse=True)
        rows = []
        for name in sorted({label(c) for c in members}):
            row = [name]
            for dt in dts:
                c = next((c for c in members if label(c) == name and c["dt"] == dt), None)
                if c is None:
                    row.append("—")
                    continue
                m = c["rigid"]["contact"]
                outcome = "stands" if m["stands"] else "falls"
                wrong = m["stands"] == expected_to_fall(scene)
                cell = f"{outcome} {m['drift']:.2g}"
                row.append(f"**{cell}**" if wrong else cell)
            rows.append(row)
        r.para(f"**{scene}** — must {'fall' if expected_to_fall(scene) else 'stand'}")
        r.table(["engine/method"] + [f"dt {dt:.3g} s" for dt in dts], rows)


def render_stand_limits(r, limits, label):
    if not limits:
        return
    r.heading("The largest step a stack stands at", 3)
    r.para("A stability limit for contact: from dt_max the step is halved until the stack stands at the end of its "
           "run, then bisected to 1 % between the largest step that stood and the smallest that fell. Standing "
           "need not be monotone in dt: this is the limit that search finds, with the largest displacement (m) on "
           "either side of it.")
    rows = []
    for c in sorted(limits, key=lambda c: (c["scene"], label(c))):
        if c.get("limit_dt") is None:
            what = c.get("status_detail") or "—"
            at = c.get("stands_at") or c.get("falls_down_to")
            rows.append([c["scene"], label(c), what, f"{at:.3g}" if at else "—",
                         f"{c['drift']:.2g}" if c.get("drift") is not None else "—", "—"])
            continue
        rows.append([c["scene"], label(c), f"{c['limit_dt']:.3g}", f"{c['falls_dt']:.3g}",
                     f"{c['drift']:.2g}" if c.get("drift") is not None else "—",
                     f"{c['falls_drift']:.2g}" if c.get("falls_drift") is not None else "—"])
    r.table(["scene", "engine/method", "stands up to dt (s)", "falls at dt (s)", "displacement at the limit (m)",
             "displacement past it (m)"], rows)


def render_cost(r, contact, label, plt, fit_slope):
    piles = [c for c in contact if c["scene"].startswith(("pyramid", "box_rain")) and c.get("wall_ns")]
    if not piles:
        return
    r.heading("Cost against the number of bodies", 3)
    r.para("The stepping loop's median time per step on the pyramids (10 to 100 boxes at the base, 55 to 5050 "
           "bodies) at one dt, against the number of bodies, and the exponent of a least-squares fit of log cost "
           "against log n. Engines with worker threads run on one unless the label says `threads=2` (PhysX: "
           "a dispatcher of two workers; Jolt: a pool of one worker beside the caller; Box2D v3: its own "
           "scheduler with two workers).")
    series = {}
    for c in piles:
        if not c["scene"].startswith("pyramid"):
            continue
        key = f"{label(c)} ({'2-D' if c['scene'].endswith('_2d') else '3-D'}, dt {c['dt']:.3g})"
        series.setdefault(key, []).append((c["rigid"]["contact"]["bodies"], c["wall_ns"] / c["steps"] / 1e6))
    rows = []
    if series:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for i, (name, pts) in enumerate(sorted(series.items())):
            pts.sort()
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker="o", markersize=3, label=name,
                      color=f"C{i % 10}", linestyle="-" if i < 10 else "--")
            slope = fit_slope([p[0] for p in pts], [p[1] for p in pts]) if len(pts) > 1 else float("nan")
            rows.append([name] + [f"{p[1]:.3g} ({p[0]})" for p in pts] + [f"{slope:.2f}"])
        ax.set(title="pyramids: cost of a step", xlabel="bodies", ylabel="ms per step")
        ax.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.01, 0.5))
        r.figure(fig, "contact_cost", "pyramids: the stepping loop's time per step against the bodies")
        width = max(len(row) for row in rows)
        rows = [row[:-1] + ["—"] * (width - len(row)) + row[-1:] for row in rows]
        r.table(["engine/method"] + [f"ms per step (bodies), size {k + 1}" for k in range(width - 2)]
                + ["exponent"], rows)
    rain = [c for c in piles if c["scene"].startswith("box_rain")]
    if rain:
        r.table(["scene", "engine/method", "dt (s)", "bodies", "ms per step", "kinetic energy at the end (J)"],
                [[c["scene"], label(c), f"{c['dt']:.3g}", c["rigid"]["contact"]["bodies"],
                  f"{c['wall_ns'] / c['steps'] / 1e6:.3g}", f"{c['rigid']['contact']['end_kinetic']:.3g}"]
                 for c in sorted(rain, key=lambda c: (c["scene"], label(c)))])


def render_self_convergence(r, runs, label, sci):
    if not runs:
        return
    r.heading("Convergence to itself", 3)
    r.para("Where no closed form exists (a stack, a fall), each engine's distance between its final state at dt "
           "and at dt/2 over a short horizon (the largest over the centres and axis tips, m), and the order fitted "
           "to those distances: it says whether an engine converges at all on a contact scene and how fast, not "
           "whether its limit is right (the closed-form scenes say that). Contact makes most engines first order "
           "at best; a distance that does not shrink is a solver that does not converge.")
    rows = []
    for c in sorted(runs, key=lambda c: (c["scene"], label(c))):
        order = c.get("measured_order")
        rows.append([c["scene"], label(c), f"{c['horizon']:.3g}",
                     ", ".join("—" if d is None else f"{d:.2g}" for d in c.get("max_pos", [])),
                     f"{c['dt'][0]:.3g} … {c['dt'][-1]:.3g}" if c.get("dt") else "—",
                     "—" if order is None else f"{order:.2f}"])
    r.table(["scene", "engine/method", "horizon (s)", "distance to dt/2 (m), coarse to fine", "dt (s)",
             "order"], rows)

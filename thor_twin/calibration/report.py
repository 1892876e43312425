"""Reports of calibration and sensitivity campaigns: a folder with index.html, PNG figures and
the JSON, written through :func:`thor_twin.io.atomic.atomic_dir` (whole or not at all). Figures
and HTML are built with the shared report helpers (:mod:`thor_twin.report.plots`,
:mod:`thor_twin.report.html`)."""
from __future__ import annotations

import json
import math

import numpy as np

from ..io.atomic import atomic_dir
from ..report import html as H
from ..report.plots import new_figure, plot_overlay, save_png


def _rated_signal(record, code, cfc):
    """A channel as the rating saw it: filtered with the rating's CFC unless already filtered."""
    from ..signals import cfc_filter

    ch = record.find(code)
    if ch is None:
        return None
    if ch.parsed.filter_class != "0" or not cfc:
        return ch.values
    return cfc_filter(ch.values, record.dt, cfc)


def _channel_info(code):
    """(CFC class, readable name) of a code from its filter letter or the channel map (its exact
    code, else the first entry with its match key)."""
    from ..channels import ChannelCode, load_channel_map

    parsed = ChannelCode.parse(code)
    spec = load_channel_map().find(code)
    return parsed.cfc or (spec.cfc if spec is not None else None), (spec.name if spec is not None else code)


def channels_figure(reference, curves: dict, scores: dict, title: str):
    """One panel per rated channel: the test and each twin curve, filtered as rated; the panel
    title carries the channel's score for each curve."""
    from ..signals import feasible_cfc

    codes = list(scores)
    ncol = 3 if len(codes) > 4 else max(1, len(codes))
    nrow = math.ceil(len(codes) / ncol)
    fig = new_figure(4.3 * ncol, 2.9 * nrow + 0.5, dpi=90)
    fig.suptitle(title, fontsize=10)
    for k, code in enumerate(codes):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        cfc, name = _channel_info(code)
        if cfc:  # the class the rating applied: the highest possible at the slower record's rate
            cfc = feasible_cfc(cfc, max(r.dt for r in (reference, *curves.values())))
        ref = _rated_signal(reference, code, cfc)
        twin = {label: _rated_signal(rec, code, cfc) for label, rec in curves.items()}
        unit = reference.channels[code].unit if code in reference.channels else ""
        score_text = " → ".join(f"{v:.3f}" for v in scores[code])
        plot_overlay(ax, reference.t, {k_: v for k_, v in twin.items() if v is not None}, unit, ref,
                     f"{name} [{score_text}]")
        ax.title.set_fontsize(8)
        ax.tick_params(labelsize=7)
        if k:
            ax.get_legend().remove()
    return fig


def convergence_figure(stages):
    fig = new_figure(7.0, 3.6, dpi=90)
    ax = fig.add_subplot()
    offset = 0
    for sr in stages:
        sc = np.array([h["score"] for h in sr.fit.history])
        x = offset + np.arange(1, sc.size + 1)
        ax.plot(x, sc, ".", ms=3, alpha=0.5)
        ax.plot(x, np.maximum.accumulate(sc), lw=1.8, label=f"{sr.stage.name} (best so far)")
        offset += sc.size
    ax.set_xlabel("evaluation")
    ax.set_ylabel("total rating of the stage's tests")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def scores_figure(before, after, title):
    labels, b, a = [], [], []
    for tname, ts in before.tests.items():
        for code, d in ts.channels.items():
            labels.append(f"{tname}:{code}" if len(before.tests) > 1 else code)
            b.append(d["score"])
            a.append(after.tests[tname].channels[code]["score"])
    y = np.arange(len(labels))
    fig = new_figure(7.5, 0.25 * len(labels) + 1.4, dpi=90)
    ax = fig.add_subplot()
    ax.barh(y - 0.2, b, 0.4, label=f"original (total {before.total:.3f})", color="tab:red")
    ax.barh(y + 0.2, a, 0.4, label=f"calibrated (total {after.total:.3f})", color="tab:blue")
    ax.set_yticks(y, labels, fontsize=6)
    ax.set_xlim(0, 1)
    ax.set_xlabel("channel rating")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    return fig


def write_calibration_report(out_dir, result, objective_factory, payload: dict, overwrite=False) -> None:
    """HTML + PNG report of a :class:`~thor_twin.calibration.protocol.CalibrationResult`.
    ``objective_factory(kind)`` gives the "calibration" and "validation" ReplayObjective used to
    replay the tests for the overlays."""
    with atomic_dir(out_dir, overwrite=overwrite) as tmp:
        save_png(convergence_figure(result.stages), tmp / "convergence.png")
        figures, synthetic = [], False
        for kind, before, after in (("calibration", result.before, result.after),
                                    ("validation", result.validation_before, result.validation_after)):
            if before is None:
                continue
            obj = objective_factory(kind)
            synthetic |= any(r.metadata.get("synthetic") for r in obj.records)
            save_png(scores_figure(before, after, f"{kind} tests: channel ratings"), tmp / f"scores_{kind}.png")
            figures.append((f"{kind} tests: channel ratings", f"scores_{kind}.png"))
            twin_before, twin_after = obj.replay(result.original), obj.replay(result.params)
            for i, rec in enumerate(obj.records):
                tb, ta = before.tests[rec.name], after.tests[rec.name]
                scores = {c: (tb.channels[c]["score"], ta.channels[c]["score"]) for c in tb.channels}
                fname = f"{kind}_{i:02d}.png"
                fig = channels_figure(rec, {"twin, original": twin_before[rec.name],
                                            "twin, calibrated": twin_after[rec.name]}, scores,
                                      f"{kind}: {rec.name} — rating {tb.total:.3f} → {ta.total:.3f}")
                save_png(fig, tmp / fname)
                figures.append((f"{kind} test {rec.name}", fname))
        stage_of = {n: st.stage.name for st in result.stages for n in st.stage.space.names}
        prows = []
        for p in result.space:
            o, c = result.original[p.name], result.params[p.name]
            u = result.uncertainty.get(p.name)
            prows.append([p.name, p.kind, p.unit, f"{p.lo:g} … {p.hi:g}", o, c,
                          f"{100 * (c - o) / o:+.1f} %" if o else "—",
                          f"[{u['interval'][0]:.6g}, {u['interval'][1]:.6g}]" if u else "—",
                          ("yes" if u["identifiable"] else "NO") if u else "—",
                          (f"{100 * u['lab_bias']:+.2f} / {100 * u['lab_spread']:.2f}"
                           if u and u.get("lab_bias") is not None else "—"), stage_of.get(p.name, "")])
        lab_notes = sorted({s.polish.get("lab_method") for s in result.stages if s.polish and s.polish.get("lab_method")})
        srows = [[s.stage.name, ", ".join(s.stage.tests), ", ".join(s.stage.space.names), s.fit.optimizer,
                  str(s.fit.evaluations), s.fit.score_x0, s.fit.score,
                  s.polish["score_polished"] if s.polish else "—",
                  ("yes" if s.adopted else "no") if s.polish else "—"] for s in result.stages]
        vb, va = result.validation_before, result.validation_after
        parts = []
        if synthetic:
            parts.append(H.paragraph("Synthetic data: some tests are twin-made lab data (metadata synthetic: "
                                     "true); agreement with them is not validation against reality.", "note"))
        parts += [H.paragraph(f"Metric {result.metric}; ran on {result.where}."),
                  H.paragraph(f"Calibration tests ({', '.join(result.before.tests)}): total rating "
                              f"{result.before.total:.4f} → {result.after.total:.4f}."),
                  H.paragraph(f"Validation tests, held out ({', '.join(vb.tests)}): {vb.total:.4f} → "
                              f"{va.total:.4f}." if vb else "No validation tests given."),
                  H.heading("Parameters: original vs calibrated"),
                  H.table(["parameter", "kind", "unit", "range", "original", "calibrated", "change",
                           "95 % interval", "identifiable", "lab bias / spread (% of range)", "stage"], prows),
                  H.paragraph(f"Intervals: {result.uncertainty_note}." +
                              "".join(f" {n[0].upper()}{n[1:]}." for n in lab_notes)),
                  H.heading("Stages"),
                  H.table(["stage", "tests", "parameters", "optimizer", "evaluations", "start", "best",
                           "polished", "polished adopted"], srows),
                  H.heading("Convergence"), H.image("convergence.png", "convergence")]
        for title, fname in figures:
            parts += [H.heading(title, 3), H.image(fname, title)]
        (tmp / "index.html").write_text(H.page("thor-twin calibration", parts))
        (tmp / "calibration.json").write_text(json.dumps(payload, indent=1))


def sensitivity_figures(result) -> list[tuple[str, str, object]]:
    """(title, file name, Figure) of a SensitivityResult."""
    figs = []
    names = result.space.names
    n_o, n_f = len(result.outputs), len(names)
    if result.method == "sobol":
        fig = new_figure(3.6 * n_o, 3.4, dpi=90)
        for k, o in enumerate(result.outputs):
            ax = fig.add_subplot(1, n_o, k + 1)
            idx = result.indices[o]
            x = np.arange(n_f)

            def arr(key):
                return np.nan_to_num(np.array(idx.get(key) or [0.0] * n_f, dtype=float))

            ax.bar(x - 0.2, arr("S1"), 0.4, yerr=arr("S1_conf"), label="S1")
            ax.bar(x + 0.2, arr("ST"), 0.4, yerr=arr("ST_conf"), label="ST")
            ax.set_xticks(x, names, rotation=30, ha="right", fontsize=7)
            ax.set_title(o, fontsize=9)
            ax.set_ylim(0, 1.05)
            if not k:
                ax.legend(fontsize=7)
        figs.append(("Sobol indices (first order S1, total ST, 95 % bootstrap intervals)", "sobol.png", fig))
    fig = new_figure(3.0 * n_f, 2.4 * n_o + 0.3, dpi=90)
    step = max(1, len(result.x) // 2000)
    for i, o in enumerate(result.outputs):
        for j, f in enumerate(names):
            ax = fig.add_subplot(n_o, n_f, i * n_f + j + 1)
            ax.plot(result.x[::step, j], result.y[o][::step], ".", ms=2 if len(result.x) > 200 else 5)
            ax.axhline(result.baseline[o], color="k", lw=0.8, ls="--")
            ax.tick_params(labelsize=6)
            if i == n_o - 1:
                ax.set_xlabel(f, fontsize=7)
            if j == 0:
                ax.set_ylabel(o, fontsize=7)
    figs.append(("outputs against each factor (dashed: nominal configuration)", "scatter.png", fig))
    if result.surfaces and n_f >= 2:
        fig = new_figure(4.0 * n_o, 3.4, dpi=90)
        base = result.space.vector(result.baseline_values)
        p0, p1 = result.space.parameters[0], result.space.parameters[1]
        g0, g1 = np.meshgrid(np.linspace(p0.lo, p0.hi, 41), np.linspace(p1.lo, p1.hi, 41))
        for k, o in enumerate(result.outputs):
            ax = fig.add_subplot(1, n_o, k + 1)
            grid = np.repeat(base[None, :], g0.size, axis=0)
            grid[:, 0], grid[:, 1] = g0.ravel(), g1.ravel()
            z = result.surfaces[o].predict(grid).reshape(g0.shape)
            cs = ax.contourf(g0, g1, z, levels=14, cmap="viridis")
            fig.colorbar(cs, ax=ax)
            ax.plot(result.x[:, 0], result.x[:, 1], "w.", ms=4)
            ax.set_xlabel(p0.name, fontsize=7)
            ax.set_ylabel(p1.name, fontsize=7)
            ax.set_title(f"{o} (R² {result.surfaces[o].r2:.3f})", fontsize=9)
        figs.append(("quadratic response surfaces over the first two factors (dots: design; other "
                     "factors nominal)", "surface.png", fig))
    return figs


def write_sensitivity_report(out_dir, result, payload: dict, overwrite=False) -> None:
    with atomic_dir(out_dir, overwrite=overwrite) as tmp:
        parts = [H.paragraph(f"Method {result.method}, n = {result.n}, {len(result.x)} runs + the nominal "
                             f"configuration, seed {result.seed}; ran on {result.where}."),
                 H.heading("Factors"),
                 H.table(["factor", "kind", "range", "nominal"],
                         [[p.name, p.kind, f"{p.lo:g} … {p.hi:g}", result.baseline_values[p.name]]
                          for p in result.space]),
                 H.heading("Outputs against the nominal configuration"),
                 H.table(["output", "nominal", "min", "max", "min change", "max change", "largest |change|"],
                         [[o, pc["baseline"], pc["min"], pc["max"], f"{pc['min_pct']:+.1f} %",
                           f"{pc['max_pct']:+.1f} %", f"{pc['max_abs_pct']:.1f} %"]
                          for o, pc in result.percent_changes().items()])]
        for title, fname, fig in sensitivity_figures(result):
            save_png(fig, tmp / fname)
            parts += [H.heading(title, 3), H.image(fname, title)]
        (tmp / "index.html").write_text(H.page(f"thor-twin sensitivity: {result.test}", parts))
        (tmp / "sensitivity.json").write_text(json.dumps(payload, indent=1))

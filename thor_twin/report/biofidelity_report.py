"""The biofidelity report: a folder with ``index.html``, ``biofidelity.json`` and PNG plots of a
:class:`~thor_twin.biofidelity.BiofidelityResult` (the twin against a volunteer family: corridor,
characteristic average, volunteers' and twin's runs per channel, scores, the input-frame check).
The rating itself is :mod:`thor_twin.biofidelity`; this module only draws and writes it."""
from __future__ import annotations

from pathlib import Path

from ..biofidelity import BiofidelityResult, ChannelBiofidelity, input_frame_acceleration, write_json
from ..io.atomic import atomic_dir
from ..units import G0
from . import html
from .plots import TEST_COLOR, TWIN_COLOR, display, new_figure, save_png, score_bars_figure


def plot_family(ax, channel: ChannelBiofidelity, volunteers=None, title: str = ""):
    """Volunteers' curves (grey), corridor (band), characteristic average (black) and the twin's
    runs (thin red) with their mean (dashed red) of one channel."""
    cor = channel.corridor
    tm = cor.t * 1e3
    lo, shown = display(cor.lower, channel.unit)
    hi, _ = display(cor.upper, channel.unit)
    ax.fill_between(tm, lo, hi, color="#7fb3d5", alpha=0.45, lw=0, label=f"corridor (±{cor.k:g} SD)")
    for i, rec in enumerate(volunteers.records if volunteers is not None else []):
        v, _ = display(rec.find(channel.code).values, channel.unit)
        ax.plot(rec.t * 1e3, v, color="#8c8c8c", lw=0.6, label="volunteers" if i == 0 else None)
    avg, _ = display(cor.average, channel.unit)
    ax.plot(tm, avg, color=TEST_COLOR, lw=1.8, label="characteristic average")
    for i, y in enumerate(channel.twin):
        v, _ = display(y, channel.unit)
        ax.plot(tm, v, color=TWIN_COLOR, lw=0.5, alpha=0.6, label="twin runs" if i == 0 else None)
    mean, _ = display(channel.twin.mean(axis=0), channel.unit)
    ax.plot(tm, mean, color=TWIN_COLOR, lw=1.6, ls="--", label="twin mean")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel(shown)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(title or channel.code, fontsize=9)


def channel_title(channel: ChannelBiofidelity) -> str:
    return (f"{channel.code}: ISO 18571 {channel.iso18571_score:.3f}, CORA {channel.cora_score:.3f}, "
            f"ISO 9790 {channel.biofidelity_score:.1f}")


def family_figure(channel: ChannelBiofidelity, volunteers=None):
    fig = new_figure(7.5, 4.2, dpi=100)
    plot_family(fig.add_subplot(), channel, volunteers, channel_title(channel))
    return fig


def overview_figure(result: BiofidelityResult):
    """All rated channels in one grid."""
    codes = list(result.channels)
    ncol = 3 if len(codes) > 4 else 2 if len(codes) > 1 else 1
    nrow = -(-len(codes) // ncol)
    fig = new_figure(4.6 * ncol, 3.3 * nrow, dpi=90)
    for i, code in enumerate(codes):
        ch = result.channels[code]
        plot_family(fig.add_subplot(nrow, ncol, i + 1), ch, result.volunteers,
                    f"{code}\nISO {ch.iso18571_score:.2f} · CORA {ch.cora_score:.2f} · 9790 {ch.biofidelity_score:.1f}")
    return fig


def frame_figure(result: BiofidelityResult):
    """The estimated acceleration of the T1 displacements' frame, per run."""
    fig = new_figure(7.0, 3.6, dpi=100)
    ax = fig.add_subplot()
    for rec in result.volunteers.records:
        est = input_frame_acceleration(rec)
        if est is not None:
            ax.plot(est[0] * 1e3, est[1] / G0, lw=0.8, label=rec.name.rsplit("_", 1)[-1])
    ax.axhline(0.0, color="#444", lw=0.8)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("T1 ACX − d²(T1 DSX)/dt² (g)")
    ax.set_title("frame acceleration of the T1 displacement data (0 if inertial)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=4)
    return fig


def write_biofidelity_report(result: BiofidelityResult, folder, overwrite: bool = False) -> Path:
    """``index.html``, ``biofidelity.json`` and PNG plots (one per channel, an overview, scores,
    the input-frame check) in ``folder`` (written atomically)."""
    doc = result.to_json()
    with atomic_dir(folder, overwrite=overwrite) as tmp:
        write_json(result, tmp / "biofidelity.json")
        save_png(overview_figure(result), tmp / "overview.png")
        iso = {c: ch.iso18571_score for c, ch in result.channels.items()}
        save_png(score_bars_figure(iso, result.iso18571_total, "ISO/TS 18571 against the characteristic average"),
                 tmp / "scores_iso18571.png")
        cor = {c: ch.cora_score for c, ch in result.channels.items()}
        save_png(score_bars_figure(cor, result.cora_total, "CORA against the characteristic average"),
                 tmp / "scores_cora.png")
        data = ("synthetic data (metadata synthetic: true): agreement with it is not validation against "
                "reality" if result.synthetic else "real data (not synthetic)")
        parts = [html.paragraph(f"{len(result.runs)} volunteer runs ({', '.join(result.runs)}) from "
                                f"{result.folder}; {data}. The twin's head-neck (rig nbdl) "
                                "is driven by each run's own T1 motion; nothing is fitted to the volunteers."),
                 html.table(["total", "value"],
                            [("ISO/TS 18571 (against characteristic average)", doc["iso18571_total"]),
                             ("CORA (against characteristic average)", doc["cora_total"]),
                             (f"ISO 9790 style biofidelity (0-10, {doc['biofidelity_class']})",
                              doc["biofidelity_rating"]),
                             ("ISO/TS 18571 paired (twin run vs its own volunteer run)",
                              doc["iso18571_paired_total"])]),
                 html.heading("Channels"),
                 html.table(["channel", "twin", "ISO 18571", "CORA", "ISO 9790", "inside corridor",
                             "paired ISO 18571"],
                            [(c, d["twin_code"], d["iso18571"], d["cora"], d["biofidelity"],
                              d["inside_corridor_fraction"], d["iso18571_paired"])
                             for c, d in doc["channels"].items()]),
                 html.image("overview.png", "all channels"),
                 html.image("scores_iso18571.png", "ISO 18571 scores"),
                 html.image("scores_cora.png", "CORA scores")]
        for code, ch in result.channels.items():
            name = f"channel_{code}.png"
            save_png(family_figure(ch, result.volunteers), tmp / name)
            parts += [html.heading(code, 3), html.image(name, code)]
        if result.frame_check:
            save_png(frame_figure(result), tmp / "input_frame.png")
            parts += [html.heading("Input frame check"),
                      html.paragraph(doc["input_frame_check"]["what"] + "; family mean over 80-180 ms: "
                                     f"{doc['input_frame_check']['family_mean_80_180ms_g']:.2f} g."),
                      html.image("input_frame.png", "input frame acceleration")]
        cm = doc["corridor_method"]
        parts.append(html.paragraph(f"Corridor method: {cm['name']} ({cm['chosen_by']}): {cm['why']}; "
                                    f"{cm['time_base']}.", "note"))
        parts.append(html.paragraph(doc["method"]["corridor"] + ". " + doc["method"]["scores"] + ".", "note"))
        (tmp / "index.html").write_text(html.page(f"Biofidelity: twin vs volunteers ({result.test})", parts))
    return Path(folder)

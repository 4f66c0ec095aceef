"""Figures say what they show: legends, honest titles, and no text cut off at the edges."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from rbfnav import Config, TDLearner, evaluate, load_map
from rbfnav.experiments.protocol import Criterion
from rbfnav.model import Model
from rbfnav.plotting import learning_curves, map_figure, model_figure


def _texts(fig):
    """The texts a reader needs: titles, axis labels, legends and the tick labels in view."""
    out = [fig._suptitle] if fig._suptitle is not None else []
    for ax in fig.axes:
        out += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        legend = ax.get_legend()
        if legend is not None:
            out += list(legend.get_texts())
        if ax.name != "3d":
            for axis in (ax.xaxis, ax.yaxis):
                lo, hi = sorted(axis.get_view_interval())
                out += [t.label1 for t in axis.get_major_ticks() if lo <= t.get_loc() <= hi]
    return out


def _texts_outside(fig) -> list[str]:
    """The texts of :func:`_texts` that reach beyond the figure's edges (after drawing it)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    bad = []
    for text in _texts(fig):
        if not text.get_visible() or not text.get_text().strip():
            continue
        e = text.get_window_extent(renderer)
        if e.x0 < box.x0 - 1 or e.x1 > box.x1 + 1 or e.y0 < box.y0 - 1 or e.y1 > box.y1 + 1:
            bad.append(text.get_text())
    return bad


@pytest.fixture(scope="module")
def model():
    world = load_map("paper-fig6")
    learner = TDLearner(world, Config(max_steps=1500), seed=0)
    learner.learn(2)
    return Model(world, learner.config, learner.prbf, {"episodes": 2})


def test_model_figure_has_a_legend_and_nothing_cut(model):
    ev = evaluate(model.world, model.prbf, model.config, 4, seed=0)
    ok = [r.success for r in ev.rollouts]
    title = "a long title that says what the figure counts, " * 4
    fig = model_figure(model, ev.paths, ok, title)
    legend = fig.axes[0].get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == [f"reached the target ({sum(ok)})", f"failed ({len(ok) - sum(ok)})"]
    assert _texts_outside(fig) == []


def test_learning_curves_title_fits_one_narrow_panel():
    curves = {("fig3", "basic"): [[(10, 0.5, 1.3, True), (20, 0.9, 1.1, True)]]}
    fig = learning_curves(curves, Criterion())
    assert _texts_outside(fig) == []
    assert "\n" in fig._suptitle.get_text()  # wrapped, not cut


def test_map_figure_fits():
    assert _texts_outside(map_figure(load_map("paper-fig4"))) == []


def test_the_layout_check_sees_a_cut_title():
    fig = map_figure(load_map("paper-fig4"))
    fig.suptitle("x" * 400)
    assert _texts_outside(fig)
    assert np.isfinite(fig.get_figwidth())

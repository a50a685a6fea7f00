"""The chapters' figures: each helper draws, and draws what the library computes."""

import logging

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import rotations as rot  # noqa: E402
from rotations import Quaternion, plot  # noqa: E402


@pytest.mark.parametrize(
    ("name", "args", "n_axes"),
    [
        ("plane_rotation_figure", (), 1),
        ("principal_axes_figure", (), 3),
        ("composition_order_figure", (), 2),
        ("right_hand_rule_figure", (), 1),
        ("double_cover_figure", (), 2),
        ("operation_counts_figure", ((16, 12), (27, 18)), 1),
        ("interpolation_figure", (Quaternion.identity(), Quaternion(0, 1, 1, 0)), 2),
        ("drift_figure", (np.arange(1, 4), {"a": np.array([1e-16, 1e-15, 1e-14])}), 1),
        ("half_turns_figure", (), 2),
        ("frame_figure", (rot.rot_x(0.3),), 1),
    ],
)
def test_figures_draw(name, args, n_axes):
    fig = getattr(plot, name)(*args)
    assert len(fig.axes) == n_axes
    fig.canvas.draw()  # rendering must not raise


def test_plane_figure_draws_the_library_rotation():
    fig = plot.plane_rotation_figure(0.5)
    purple = fig.axes[0].lines[1].get_xydata().T
    grey = fig.axes[0].lines[0].get_xydata().T
    assert np.allclose(purple, rot.plane_rotation(0.5) @ grey)


def test_animation_is_self_contained_html_with_alt_text():
    html = plot.frame_animation(
        [rot.rot_z(t) for t in np.linspace(0, 1, 3)], alt='three "frames"', labels=list("abc")
    ).data
    assert 'alt="three &quot;frames&quot;"' in html
    assert "data:image/png;base64" in html
    assert "http://" not in html and "https://" not in html  # nothing fetched from outside


@pytest.mark.parametrize("make", [plot.euler_explorer, plot.quaternion_explorer,
                                  plot.axis_angle_explorer])  # fmt: skip
def test_explorers_build_and_redraw(make, caplog):
    # ipywidgets catches an exception of the redraw and, outside IPython, only logs it: a
    # logged record is the failure to look for
    with caplog.at_level(logging.WARNING):
        box = make()
        controls = box.children[0]
        sliders = [w for w in controls.children if hasattr(w, "value") and hasattr(w, "min")]
        assert len(sliders) in (3, 4)
        for s in sliders:  # every setting redraws, the degenerate zero ones included
            s.value = 0.0
        controls.update()
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING], caplog.text


def test_an_explorer_whose_redraw_fails_is_caught(monkeypatch, caplog):
    monkeypatch.setattr(plot, "frame_figure", lambda *a: 1 / 0)
    with caplog.at_level(logging.WARNING):
        plot.euler_explorer("xyz")
    assert "ZeroDivisionError" in caplog.text


def test_without_matplotlib_the_error_names_the_extra():
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "try:\n    import rotations.plot\nexcept ImportError as e:\n    print(e)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert "plot" in out.stdout and "pip install" in out.stdout, out.stdout + out.stderr

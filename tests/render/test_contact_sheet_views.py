"""Contact-sheet cameras (no OpenGL needed): each view frames the shape, and a view that would
see a flat shape edge on turns towards its surface."""

import numpy as np
import pytest

from tritex.render.contact_sheet import EDGE_ON_TILT, VIEWS, _camera


def projected_extents(points, view):
    mvp, _ = _camera(points, np.array(VIEWS[view][0]), np.array(VIEWS[view][1]))
    clip = np.c_[points, np.ones(len(points))] @ mvp.T
    return np.ptp(clip[:, 0]), np.ptp(clip[:, 1])


SHEET = np.stack(np.meshgrid(np.linspace(0, 10, 11), np.linspace(0, 2, 3), [0.0]),
                 axis=-1).reshape(-1, 3)  # 10 x 2 in the plane z = 0
BOX = np.stack(np.meshgrid([0.0, 1.0], [0.0, 2.0], [0.0, 3.0]), axis=-1).reshape(-1, 3)


@pytest.mark.parametrize("view", ["left", "top"])
def test_edge_on_views_of_a_sheet_turn_to_show_it(view):
    # Left sees the sheet's 2-unit side, its 10-unit length foreshortened to 10 sin(tilt);
    # top sees the 10-unit length, the 2-unit depth foreshortened to 2 sin(tilt).
    s = np.sin(np.radians(EDGE_ON_TILT))
    scale = 1.05 * np.linalg.norm([5, 1])
    want = (10 * s, 2) if view == "left" else (10, 2 * s)
    assert projected_extents(SHEET, view) == pytest.approx(np.array(want) / scale)


@pytest.mark.parametrize("view", ["front", "back"])
def test_views_facing_a_sheet_are_left_alone(view):
    w, h = projected_extents(SHEET, view)
    radius = np.linalg.norm([5, 1])
    assert w == pytest.approx(10 / (1.05 * radius)) and h == pytest.approx(2 / (1.05 * radius))


def test_a_solid_is_seen_straight_from_every_side():
    radius = np.linalg.norm([0.5, 1, 1.5])
    for view, (w, h) in {"front": (1, 2), "left": (3, 2), "top": (1, 3)}.items():
        assert projected_extents(BOX, view) == pytest.approx((w / (1.05 * radius),
                                                              h / (1.05 * radius)))

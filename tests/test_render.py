"""The headless renderer's pictures read back pixel by pixel: what stands in front is
drawn over what stands behind it, whatever the order the parts are given in, and a
parallel projection draws a cube seen face-on as a square."""

import io

import numpy as np
import pytest
import trimesh
from PIL import Image

from omniwheel.export.render import render_png

RED, BLUE = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)


def _pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def _box(centre, size=(10.0, 10.0, 10.0)):
    return trimesh.creation.box(extents=size).apply_translation(centre)


@pytest.mark.parametrize("order", [0, 1])
def test_the_nearer_part_hides_the_farther_whatever_the_order(order):
    """Seen from +x (elev 0, azim 0): a red cube at x = 0 before a blue one at x = -20."""
    items = [(_box((0, 0, 0)), RED), (_box((-20, 0, 0), (10, 30, 30)), BLUE)]
    img = _pixels(render_png(items[::-1] if order else items, elev=0.0, azim=0.0, size_px=(400, 400)))
    h, w, _ = img.shape
    centre = img[int(h * 0.525), w // 2]  # the axes fill the top 95 % of the picture
    assert centre[0] > 100 and centre[2] < 60, centre  # red, shaded
    reddish = (img[..., 0] > 100) & (img[..., 2] < 60)
    bluish = (img[..., 2] > 100) & (img[..., 0] < 60)
    assert reddish.sum() > 0 and bluish.sum() > reddish.sum()  # the larger blue one shows round the red


def test_a_cube_seen_face_on_is_a_square():
    img = _pixels(render_png([(_box((0, 0, 0)), RED)], elev=0.0, azim=0.0, size_px=(500, 400)))
    ys, xs = np.nonzero((img[..., 0] > 100) & (img[..., 1] < 80))
    width, height = xs.max() - xs.min() + 1, ys.max() - ys.min() + 1
    assert abs(width - height) <= 2 and width > 50

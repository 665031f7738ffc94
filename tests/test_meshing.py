"""The plane kernels the bracket's design and checks stand on: they leave out the
pairs that cannot matter, and must answer as measuring every pair does."""

import math

import numpy as np
import pytest

from omniwheel.core.meshing import inside_loops, segment_distances


def _every_pair(x, a, b, floor=1e-300):
    """The broadcast form, every point against every segment."""
    e = b - a
    t = np.clip(((x[:, None, 0] - a[None, :, 0]) * e[None, :, 0] + (x[:, None, 1] - a[None, :, 1]) * e[None, :, 1])
                / np.maximum(e[:, 0] * e[:, 0] + e[:, 1] * e[:, 1], floor)[None], 0.0, 1.0)
    dx = x[:, None, 0] - (a[None, :, 0] + t * e[None, :, 0])
    dy = x[:, None, 1] - (a[None, :, 1] + t * e[None, :, 1])
    return np.sqrt(dx * dx + dy * dy).min(axis=1)


def _crossings(x, polygons):
    """Even-odd crossings counted against every edge."""
    n = np.zeros(len(x), dtype=int)
    for p in polygons:
        q = np.roll(p, -1, axis=0)
        straddle = (p[None, :, 1] > x[:, None, 1]) != (q[None, :, 1] > x[:, None, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            xs = p[None, :, 0] + (x[:, None, 1] - p[None, :, 1]) * (q[None, :, 0] - p[None, :, 0]) / (
                q[None, :, 1] - p[None, :, 1])
        n += np.count_nonzero(straddle & (xs > x[:, None, 0]), axis=1)
    return n % 2 == 1


def _outline(rng, m):
    t = np.sort(rng.uniform(0, 2 * math.pi, m))
    r = rng.uniform(20, 50, m)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


@pytest.mark.parametrize("seed", range(12))
def test_segment_distances_equal_every_pair_to_the_bit(seed):
    rng = np.random.default_rng(seed)
    outer = _outline(rng, int(rng.integers(3, 700)))
    hole = 0.3 * outer[::-1]
    a = np.vstack([outer, hole])
    b = np.vstack([np.roll(outer, -1, axis=0), np.roll(hole, -1, axis=0)])
    x = rng.uniform(-60, 60, (int(rng.integers(1, 3000)), 2))
    if seed % 3 == 0:  # a grid, as the bracket's medial path measures
        g = np.arange(-55, 55, 0.9)
        x = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    for floor in (1e-300, 1e-12):
        assert np.array_equal(segment_distances(x, a, b, floor=floor), _every_pair(x, a, b, floor))


def test_segment_distances_to_a_square_in_closed_form():
    c = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    a, b = c, np.roll(c, -1, axis=0)
    x = np.array([[0.5, 0.5], [0.2, 0.5], [2.0, 2.0], [0.5, -3.0], [1.0, 1.0]])
    want = [0.5, 0.2, math.sqrt(2.0), 3.0, 0.0]
    assert segment_distances(x, a, b) == pytest.approx(want, abs=1e-15)
    many = np.repeat(x, 400, axis=0)  # more points than a block: the blocks' order is undone
    assert np.array_equal(segment_distances(many, a, b), np.repeat(segment_distances(x, a, b), 400))


@pytest.mark.parametrize("seed", range(12))
def test_inside_loops_counts_as_every_edge_does(seed):
    rng = np.random.default_rng(100 + seed)
    outer = _outline(rng, int(rng.integers(3, 900)))
    hole = 0.3 * outer
    x = rng.uniform(-55, 55, (int(rng.integers(1, 5000)), 2))
    x[: min(len(x), len(outer)), 1] = outer[: min(len(x), len(outer)), 1]  # on the vertices' own heights
    got = inside_loops(x, [outer, hole], [(1.0, 2.0, 5.0)])
    want = _crossings(x, [outer, hole]) != ((x[:, 0] - 1) ** 2 + (x[:, 1] - 2) ** 2 < 25.0)
    assert np.array_equal(got, want)


def test_inside_loops_of_a_ring_in_closed_form():
    t = np.linspace(0, 2 * math.pi, 4000, endpoint=False)
    circle = np.column_stack([np.cos(t), np.sin(t)])
    r = np.linspace(0.0, 3.0, 601)[1:-1]
    x = np.column_stack([r, np.full_like(r, 1e-7)])
    inside = inside_loops(x, [2.0 * circle, 1.0 * circle])
    ring = (r > 1.0 + 1e-6) & (r < 2.0 - 1e-6)
    clear = (np.abs(r - 1.0) > 1e-6) & (np.abs(r - 2.0) > 1e-6)
    assert np.array_equal(inside[clear], ring[clear])

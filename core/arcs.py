"""Outlines as lines and true arcs, the way a laser's controller and a CAD
kernel want them, from the polygons the design works on.

A closed contour is a list of (x, y, bulge) vertices, the DXF LWPOLYLINE
convention: the edge from a vertex to the next is straight when its bulge is
0, else an arc whose bulge is tan(sweep / 4), negative when clockwise.
`fit_arcs` finds the longest runs of a polygon's vertices that lie on one
circle, within a tolerance, and makes each an arc: the round offsets and
openings that shaped the outline become the arcs they were sampled from.
"""

from __future__ import annotations

import math

import numpy as np

Contour = list[tuple[float, float, float]]

CORNER_DEG = 30.0  # an arc never runs through a vertex that turns more than this
MAX_RADIUS_MM = 5000.0  # flatter than this is a line


def fit_arcs(loop: np.ndarray, tol: float, chord_tol: float) -> Contour:
    """The closed polygon `loop` (n x 2) as lines and arcs: every vertex of the
    polygon lies within `tol` of the contour, every arc passes through its
    run's end vertices, and no arc strays more than `chord_tol` from the chords
    it replaces (a polygon inscribed in a curve to a sagitta of `chord_tol`
    becomes that curve).  Runs of collinear segments become one line."""
    p = np.asarray(loop, dtype=float)
    n = len(p)
    if n < 3:
        raise ValueError("a contour needs three vertices")
    turn = _turns(p)
    corners = np.flatnonzero(np.abs(turn) > math.radians(CORNER_DEG))
    # start where an arc cannot run through: at a corner, else at the longest edge's start
    seg = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)
    start = int(corners[0]) if len(corners) else int(np.argmax(seg))
    q = np.roll(p, -start, axis=0)
    q = np.vstack([q, q[:1]])  # the run closes on its start
    corner = np.roll(np.abs(turn) > math.radians(CORNER_DEG), -start)
    out: Contour = []
    i = 0
    while i < n:
        j = _longest_arc(q, corner, i, tol, chord_tol)
        if j is None:
            j = _longest_line(q, i, tol)
            out.append((float(q[i, 0]), float(q[i, 1]), 0.0))
        else:
            out.append((float(q[i, 0]), float(q[i, 1]), _bulge_through(q[i], q[(i + j) // 2], q[j])))
        i = j
    return out


def _turns(p: np.ndarray) -> np.ndarray:
    """Signed turning angle at each vertex of a closed polygon."""
    a = p - np.roll(p, 1, axis=0)
    b = np.roll(p, -1, axis=0) - p
    return np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(axis=1))


def _circle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, float] | None:
    """The circle through three points, or None when they are (nearly) collinear."""
    d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
    if abs(d) < 1e-12:
        return None
    aa, bb, cc = a @ a, b @ b, c @ c
    centre = np.array([aa * (b[1] - c[1]) + bb * (c[1] - a[1]) + cc * (a[1] - b[1]),
                       aa * (c[0] - b[0]) + bb * (a[0] - c[0]) + cc * (b[0] - a[0])]) / d
    return centre, float(np.linalg.norm(a - centre))


def _arc_ok(q: np.ndarray, corner: np.ndarray, i: int, j: int, tol: float, chord_tol: float) -> bool:
    if corner[i + 1:j].any():
        return False
    run = q[i:j + 1]
    fit = _circle(run[0], run[(j - i) // 2], run[-1])
    if fit is None:
        return False
    centre, r = fit
    if r > MAX_RADIUS_MM:
        return False
    if np.abs(np.linalg.norm(run - centre, axis=1) - r).max() > tol:
        return False
    chords = np.linalg.norm(np.diff(run, axis=0), axis=1)
    if (r - np.sqrt(np.maximum(r * r - chords * chords / 4, 0.0))).max() > chord_tol:
        return False  # an arc this sharp strays too far from the chords it replaces
    # the run must go round the centre one way, less than a full turn
    ang = np.unwrap(np.arctan2(run[:, 1] - centre[1], run[:, 0] - centre[0]))
    steps = np.diff(ang)
    if not (np.all(steps > 0) or np.all(steps < 0)) or abs(ang[-1] - ang[0]) >= 2 * math.pi - 1e-6:
        return False
    return True


def _longest_arc(q: np.ndarray, corner: np.ndarray, i: int, tol: float, chord_tol: float) -> int | None:
    """The farthest vertex j > i + 1 such that vertices i..j lie on one circle; None if none does."""
    n = len(q) - 1
    best = None
    j = i + 2
    while j <= n and _arc_ok(q, corner, i, j, tol, chord_tol):
        best = j
        j += 1
    return best


def _longest_line(q: np.ndarray, i: int, tol: float) -> int:
    """The farthest vertex j such that vertices i..j lie within tol of the chord i -> j."""
    n = len(q) - 1
    j = i + 1
    while j + 1 <= n:
        a, b = q[i], q[j + 1]
        e = b - a
        length = float(np.linalg.norm(e))
        mid = q[i + 1:j + 1] - a
        off = np.abs(mid[:, 0] * e[1] - mid[:, 1] * e[0]) / max(length, 1e-300)
        if off.max() > tol:
            break
        j += 1
    return j


def _bulge_through(a: np.ndarray, m: np.ndarray, b: np.ndarray) -> float:
    """Bulge of the arc from a through m to b."""
    centre, _ = _circle(a, m, b)
    t0, tm, t1 = (math.atan2(p[1] - centre[1], p[0] - centre[0]) for p in (a, m, b))
    ccw = ((tm - t0) % (2 * math.pi)) < ((t1 - t0) % (2 * math.pi))
    sweep = (t1 - t0) % (2 * math.pi)
    return math.tan(sweep / 4) if ccw else -math.tan((2 * math.pi - sweep) / 4)


def bulge(centre: tuple[float, float], a: tuple[float, float], b: tuple[float, float], ccw: bool) -> float:
    """Bulge of the arc from a to b about centre: tan(sweep / 4), negative when clockwise."""
    t0 = math.atan2(a[1] - centre[1], a[0] - centre[0])
    t1 = math.atan2(b[1] - centre[1], b[0] - centre[0])
    sweep = (t1 - t0) % (2 * math.pi)
    if not ccw:
        sweep = sweep - 2 * math.pi
    return math.tan(sweep / 4)


def arc_geometry(a: tuple[float, float], b: tuple[float, float], bulge: float) -> tuple[np.ndarray, float, float, float]:
    """Centre, radius, start angle and signed sweep of the arc from a to b with this bulge."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    sweep = 4 * math.atan(bulge)
    chord = b - a
    c = float(np.linalg.norm(chord))
    r = c / (2 * abs(math.sin(sweep / 2)))
    # the centre lies on the chord's bisector, to the left for a counter-clockwise arc
    h = r * math.cos(sweep / 2)
    normal = np.array([-chord[1], chord[0]]) / c
    centre = (a + b) / 2 + math.copysign(1.0, bulge) * h * normal
    t0 = math.atan2(a[1] - centre[1], a[0] - centre[0])
    return centre, r, t0, sweep


def sample(contour: Contour, sagitta: float) -> np.ndarray:
    """The contour as a polygon whose chords stray less than `sagitta` from its arcs
    (vertices on them), for inside tests and pictures."""
    pts = []
    k = len(contour)
    for n in range(k):
        x, y, bulge = contour[n]
        nx, ny, _ = contour[(n + 1) % k]
        pts.append(np.array([[x, y]]))
        if bulge == 0.0:
            continue
        centre, r, t0, sweep = arc_geometry((x, y), (nx, ny), bulge)
        step = 2 * math.acos(max(-1.0, 1 - sagitta / r)) if sagitta < r else math.pi / 2
        m = max(1, int(math.ceil(abs(sweep) / step)))
        t = t0 + sweep * np.arange(1, m) / m
        pts.append(np.column_stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)]))
    return np.vstack(pts)


def edge_lengths(contour: Contour) -> np.ndarray:
    """The length of every edge (line or arc) of a closed contour."""
    out = []
    k = len(contour)
    for n in range(k):
        x, y, bulge = contour[n]
        nx, ny, _ = contour[(n + 1) % k]
        c = math.hypot(nx - x, ny - y)
        if bulge == 0.0:
            out.append(c)
        else:
            _, r, _, sweep = arc_geometry((x, y), (nx, ny), bulge)
            out.append(r * abs(sweep))
    return np.array(out)


def contour_area(contour: Contour) -> float:
    """Signed area (counter-clockwise positive): the polygon of its vertices plus
    each arc's circular segment, exactly."""
    p = np.array([(x, y) for x, y, _ in contour])
    q = np.roll(p, -1, axis=0)
    area = 0.5 * float((p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]).sum())
    for (x, y, bulge), b in zip(contour, q):
        if bulge != 0.0:
            _, r, _, sweep = arc_geometry((x, y), b, bulge)
            area += math.copysign(0.5 * r * r * (abs(sweep) - math.sin(abs(sweep))), sweep)
    return area

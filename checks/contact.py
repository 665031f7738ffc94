"""The contact trace's second method: the wheel-centre height read off the meshes
(the closed form is `omniwheel.wheel.contact`)."""

from __future__ import annotations

import numpy as np


def mesh_trace(points: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Wheel-centre height and the contact's offset from the mid-plane, from mesh
    vertices (wheel frame, mm): a polytope's support is reached at a vertex."""
    d = np.column_stack([np.cos(psi), np.sin(psi)])
    height, lateral = np.empty(len(psi)), np.empty(len(psi))
    for k in range(0, len(psi), 1000):
        proj = d[k:k + 1000] @ points[:, :2].T
        best = np.argmax(proj, axis=1)
        height[k:k + 1000] = proj[np.arange(len(best)), best]
        lateral[k:k + 1000] = points[best, 2]
    return height, lateral

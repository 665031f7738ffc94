"""A part as the shop and the checks see it: one unique solid with its identity."""

from __future__ import annotations

from dataclasses import dataclass

import trimesh

FIT_PROBE_MM = 1e-3  # how far a fitted part's probe lies inside it


@dataclass(frozen=True)
class Part:
    name: str  # file stem, e.g. "roller_big"
    part_number: str  # e.g. "OW-101"
    title: str  # what a person calls it
    material: str
    density_g_cm3: float
    quantity: int  # how many one wheel needs
    mesh: trimesh.Trimesh  # in the part's own frame, mm
    exact_volume_mm3: float  # from the exact geometry where there is one, else the mesh's
    stock: str = ""  # what the shop starts from
    catalogue_mass_kg: float | None = None  # a bought part's mass from its maker (its mesh is an envelope)
    # the part shrunk FIT_PROBE_MM on every face, and its press fits' interference more where it has them:
    # touching nothing it is joined to, it proves those joints share no volume (None: the assembly
    # shrinks the mesh along its normals where it needs a probe)
    probe: trimesh.Trimesh | None = None
    # a solid of revolution's (x along its z, r) half-section, the one its mesh is revolved from: a pair of
    # such parts on one axis is measured in their meridian plane (`omniwheel.checks.coaxial`), its probe's
    # too where the probe is one (None: the half-section shrunk by FIT_PROBE_MM)
    profile: tuple[tuple[float, float], ...] | None = None
    probe_profile: tuple[tuple[float, float], ...] | None = None

    @property
    def volume_mm3(self) -> float:
        return float(self.mesh.volume)

    @property
    def volume_error(self) -> float:
        """Relative difference of the mesh volume from the exact one."""
        return self.volume_mm3 / self.exact_volume_mm3 - 1.0

    @property
    def mass_kg(self) -> float:
        if self.catalogue_mass_kg is not None:
            return self.catalogue_mass_kg
        return self.exact_volume_mm3 * self.density_g_cm3 * 1e-6

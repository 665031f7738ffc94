"""The OCCT kernel (cadquery-ocp) as the STEP writer uses it: wires of lines and
true arcs, revolved and extruded solids, cuts, volumes, validity, and STEP
text through an XCAF document.  Importing this module imports OCCT (most of a
second): only `omniwheel.export.step` does, when STEP is written."""

from __future__ import annotations

import functools
import math
import os
import re
import tempfile
from collections.abc import Callable

import numpy as np
from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut, BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeEdge,
    BRepBuilderAPI_MakeFace,
    BRepBuilderAPI_MakeWire,
    BRepBuilderAPI_Transform,
)
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepGProp import BRepGProp
from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder, BRepPrimAPI_MakePrism, BRepPrimAPI_MakeRevol
from OCP.GC import GC_MakeArcOfCircle
from OCP.GeomAPI import GeomAPI_Interpolate
from OCP.gp import gp_Ax1, gp_Ax2, gp_Circ, gp_Dir, gp_Pnt, gp_Trsf, gp_Vec
from OCP.GProp import GProp_GProps
from OCP.IFSelect import IFSelect_RetDone
from OCP.Interface import Interface_Static
from OCP.STEPCAFControl import STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_AsIs
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDocStd import TDocStd_Document
from OCP.TopAbs import TopAbs_SOLID
from OCP.TopExp import TopExp_Explorer
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS_Shape
from OCP.XCAFDoc import XCAFDoc_DocumentTool

from omniwheel.core.arcs import Contour, arc_geometry

try:  # OCCT 7.8's binding; OCP 8 keeps its collections in one module
    from OCP.TColgp import TColgp_HArray1OfPnt as PointArray
except ImportError:
    from OCP.collections import HArray1_gp_Pnt as PointArray

Point3 = Callable[[float, float], gp_Pnt]


def _wire(contour: Contour, at: Point3, smooth: tuple[tuple[int, int], ...] = ()):
    """A closed wire of lines and arcs; `at` maps a contour point into space.  Each span
    (first, last) of `smooth` is one cubic B-spline through those vertices instead
    (a curve given by points on it, not by its chords)."""
    w = BRepBuilderAPI_MakeWire()
    k = len(contour)
    spans = {first: last for first, last in smooth}
    n = 0
    while n < k:
        if n in spans:  # one spline to the span's last vertex; the edge on from there as any other
            last = spans[n]
            pts = PointArray(1, last - n + 1)
            for i in range(n, last + 1):
                pts.SetValue(i - n + 1, at(contour[i][0], contour[i][1]))
            spline = GeomAPI_Interpolate(pts, False, 1e-9)
            spline.Perform()
            w.Add(BRepBuilderAPI_MakeEdge(spline.Curve()).Edge())
            n = last
            continue
        x, y, b = contour[n]
        nx, ny, _ = contour[(n + 1) % k]
        n += 1
        if b == 0.0:
            edge = BRepBuilderAPI_MakeEdge(at(x, y), at(nx, ny)).Edge()
        else:
            centre, r, t0, sweep = arc_geometry((x, y), (nx, ny), b)
            tm = t0 + sweep / 2
            mid = at(centre[0] + r * math.cos(tm), centre[1] + r * math.sin(tm))
            edge = BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(at(x, y), mid, at(nx, ny)).Value()).Edge()
        w.Add(edge)
    if not w.IsDone():
        raise RuntimeError("STEP: a contour does not close")
    return w.Wire()


def revolved(contour: Contour, smooth: tuple[tuple[int, int], ...] = ()) -> TopoDS_Shape:
    """An (x, r) half-section revolved about z (x along z, r along the part's x); `smooth`
    as `_wire`'s."""
    face = BRepBuilderAPI_MakeFace(_wire(contour, lambda x, r: gp_Pnt(r, 0.0, x), smooth), True).Face()
    return BRepPrimAPI_MakeRevol(face, gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 2 * math.pi).Shape()


def rings(profile: list[tuple[float, float]]) -> TopoDS_Shape:
    """A turned part from a closed (x, r) polygon (lines only)."""
    return revolved([(x, r, 0.0) for x, r in profile])


def prism(outer: list[Contour | tuple[float, float, float]], z0: float, height: float) -> TopoDS_Shape:
    """A plate: the region inside its loops (a contour, or a circle (cx, cy, r)), holes
    the loops inside the first, extruded from z0 by height."""
    def wire(loop):
        if isinstance(loop, tuple):
            cx, cy, r = loop
            circle = gp_Circ(gp_Ax2(gp_Pnt(cx, cy, z0), gp_Dir(0, 0, 1)), r)
            return BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(circle).Edge()).Wire()
        return _wire(loop, lambda x, y: gp_Pnt(x, y, z0))

    maker = BRepBuilderAPI_MakeFace(wire(outer[0]), True)
    for hole in outer[1:]:
        w = wire(hole)
        w.Reverse()
        maker.Add(w)
    face = _fixed(maker.Face())
    return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, height)).Shape()


def _fixed(face):
    """A face whose holes are oriented the way OCCT wants them, whatever way they were given."""
    from OCP.ShapeFix import ShapeFix_Face

    fix = ShapeFix_Face(face)
    fix.FixOrientation()
    fix.Perform()
    return fix.Face()


def cylinder(radius: float, length: float, start: np.ndarray, direction: np.ndarray) -> TopoDS_Shape:
    d = np.asarray(direction, dtype=float)
    return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(*map(float, start)), gp_Dir(*map(float, d))), radius, length).Shape()


def _each(op_class, what: str, shape: TopoDS_Shape, tools: list[TopoDS_Shape]) -> TopoDS_Shape:
    """The shape with one boolean applied per tool in turn (a compound of overlapping tools is not a valid tool)."""
    for tool in tools:
        op = op_class(shape, tool)
        if not op.IsDone():
            raise RuntimeError(f"STEP: a boolean {what} failed")
        shape = op.Shape()
    return shape


def cut(shape: TopoDS_Shape, tools: list[TopoDS_Shape]) -> TopoDS_Shape:
    """The shape less each tool in turn."""
    return _each(BRepAlgoAPI_Cut, "cut", shape, tools)


def moved(shape: TopoDS_Shape, pose: np.ndarray) -> TopoDS_Shape:
    """The shape placed by a 4x4 pose (a rigid motion)."""
    return BRepBuilderAPI_Transform(shape, _trsf(pose), True).Shape()


def fuse(shape: TopoDS_Shape, tools: list[TopoDS_Shape]) -> TopoDS_Shape:
    """The shape and each tool joined in turn, the faces that meet in one surface merged."""
    from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain

    unify = ShapeUpgrade_UnifySameDomain(_each(BRepAlgoAPI_Fuse, "fuse", shape, tools), True, True, True)
    unify.Build()
    return unify.Shape()


def solids(shape: TopoDS_Shape) -> int:
    ex, n = TopExp_Explorer(shape, TopAbs_SOLID), 0
    while ex.More():
        n += 1
        ex.Next()
    return n


def volume(shape: TopoDS_Shape) -> float:
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props)
    return props.Mass()


def is_valid(shape: TopoDS_Shape) -> bool:
    return BRepCheck_Analyzer(shape).IsValid()


@functools.cache
def _quiet() -> None:
    """OCCT's messenger prints transfer statistics on stdout: errors only."""
    from OCP.Message import Message, Message_Gravity

    for printer in Message.DefaultMessenger_s().Printers():
        printer.SetTraceLevel(Message_Gravity.Message_Fail)


def _write(doc_or_shape, label: str, assembly: bool) -> bytes:
    """STEP text of an XCAF document, through a temporary file (OCCT writes files only)."""
    _quiet()
    Interface_Static.SetCVal_s("write.step.schema", "AP214IS")
    Interface_Static.SetCVal_s("write.step.unit", "MM")
    Interface_Static.SetCVal_s("write.step.product.name", label)
    writer = STEPCAFControl_Writer()
    writer.SetNameMode(True)
    writer.Transfer(doc_or_shape, STEPControl_AsIs)
    fd, path = tempfile.mkstemp(suffix=".step")
    os.close(fd)
    try:
        if writer.Write(path) != IFSelect_RetDone:
            raise RuntimeError("STEP: OCCT could not write the file")
        with open(path, "rb") as f:
            data = f.read()
    finally:
        os.unlink(path)
    return _deterministic(data)


def _deterministic(data: bytes) -> bytes:
    """The same spec gives the same bytes: the header's time stamp fixed, and the
    assembly usages numbered from 1 in each file (OCCT counts them across a process)."""
    data = re.sub(rb"FILE_NAME\('([^']*)','[^']*'", rb"FILE_NAME('\1','1980-01-01T00:00:00'", data, count=1)
    counter = iter(range(1, 1 << 30))

    def renumber(m: re.Match) -> bytes:  # the entity on one line: OCCT wraps it by the number's length
        return b"NEXT_ASSEMBLY_USAGE_OCCURRENCE('%d'" % next(counter) + re.sub(rb"\n\s*", b"", m.group(1)) + b";"

    return re.sub(rb"NEXT_ASSEMBLY_USAGE_OCCURRENCE\('\d+'(.*?);", renumber, data, flags=re.S)


def _document(title: str):
    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    return doc, tool


def part_step(name: str, shape: TopoDS_Shape, part_number: str) -> bytes:
    doc, tool = _document(name)
    label = tool.AddShape(shape, False)
    TDataStd_Name.Set_s(label, TCollection_ExtendedString(f"{part_number} {name}"))
    return _write(doc, f"{part_number} {name}", False)


def assembly_step(shapes: dict[str, tuple[str, TopoDS_Shape]],
                  placements: list[tuple[str, str, np.ndarray]]) -> bytes:
    """An assembly: each shape once (name -> (part number, shape)), and a named
    instance of it for each (instance name, shape name, 4x4 pose in mm)."""
    doc, tool = _document("wheel")
    top = tool.NewShape()
    TDataStd_Name.Set_s(top, TCollection_ExtendedString("omniwheel wheel"))
    labels = {}
    for name, (number, shape) in shapes.items():
        labels[name] = tool.AddShape(shape, False)
        TDataStd_Name.Set_s(labels[name], TCollection_ExtendedString(f"{number} {name}"))
    for instance, name, pose in placements:
        component = tool.AddComponent(top, labels[name], TopLoc_Location(_trsf(pose)))
        TDataStd_Name.Set_s(component, TCollection_ExtendedString(instance))
    tool.UpdateAssemblies()
    return _write(doc, "omniwheel wheel", True)


def _trsf(pose: np.ndarray) -> gp_Trsf:
    t = gp_Trsf()
    t.SetValues(*(float(pose[i, j]) for i in range(3) for j in range(4)))
    return t

"""OpenUSD of the base for Isaac Sim and other UsdPhysics readers (written with
usd-core): DIR/sim/usd/base.usda, the robot, and scene.usda, it on a floor; each
wheel's hub, brackets and axles are drawn from wheel_hub_visual.usdc beside them.

Metres, kilograms, Z up.  Every link is a rigid body with explicit mass, centre
of mass and principal inertia, side by side under the robot's prim (UsdPhysics
does not nest bodies), joined by revolute joints: the wheels to the base, the
rollers to their wheel, each about its frame's z.  Rollers collide by their
convex hulls (MeshCollisionAPI convexHull; each hull's points are written once,
in a class prim the rollers reference), with the covers' friction as a physics
material; a collision group keeps rollers from touching one another.

UsdPhysics has neither joint friction nor damping nor an integral drive, so the
wheel drives are velocity drives whose gain gives the paper's PI rise (80 % in
about 0.9 s on the inertia a wheel drives), held at the drive's torque; angular
drive gains and targets are per degree (deg/s), as UsdPhysics states them.

The scene asks PhysX for MuJoCo's step (1 kHz where rollers take the floor one
at a time, `omniwheel.sim.contacts`; PhysX steps at 60 Hz unless told) and its
TGS solver.  PhysX cooks a hull of at most 255 vertices and keeps 64 unless told
(`physxConvexHullCollision:hullVertexLimit`): each hull asks for 255, and what a
hull cut to 255 vertices costs is measured in MuJoCo (`omniwheel simulate
--experiment collision`, the row "hull, 255 vertices").
"""

from __future__ import annotations

import math

import numpy as np

from omniwheel.sim.model import BaseDescription, example_chassis, example_mounts
from omniwheel.sim.shapes import collision_shapes

PI_RISE_S = 0.9  # s to 80 %: the fitted drive under the paper's PI (omniwheel.sim.motor)


def quaternion(R: np.ndarray) -> tuple[float, float, float, float]:
    """(w, x, y, z) of a rotation matrix (columns: the rotated frame's axes), w >= 0."""
    R = np.asarray(R, dtype=float)
    K = np.array([[R[0, 0] - R[1, 1] - R[2, 2], R[1, 0] + R[0, 1], R[2, 0] + R[0, 2], R[2, 1] - R[1, 2]],
                  [R[1, 0] + R[0, 1], R[1, 1] - R[0, 0] - R[2, 2], R[2, 1] + R[1, 2], R[0, 2] - R[2, 0]],
                  [R[2, 0] + R[0, 2], R[2, 1] + R[1, 2], R[2, 2] - R[0, 0] - R[1, 1], R[1, 0] - R[0, 1]],
                  [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1], R[0, 0] + R[1, 1] + R[2, 2]]]) / 3
    vals, vecs = np.linalg.eigh(K)  # Bar-Itzhack: the eigenvector of the largest eigenvalue
    x, y, z, w = vecs[:, np.argmax(vals)]
    q = np.array([w, x, y, z]) * (1 if w >= 0 else -1)
    return tuple(float(c) for c in q)


def _quat(R: np.ndarray):
    from pxr import Gf

    w, x, y, z = quaternion(R)
    return Gf.Quatf(w, Gf.Vec3f(x, y, z))


def _principal(b):
    """Principal moments and the rotation (columns: principal axes in the body frame)."""
    I = np.array(b.inertia_kg_m2, dtype=float)
    moments, axes = np.linalg.eigh(I)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    return moments, axes


def _xform(stage, path: str, pos, R):
    from pxr import Gf, UsdGeom

    x = UsdGeom.Xform.Define(stage, path)
    x.AddTranslateOp().Set(Gf.Vec3d(*map(float, pos)))
    x.AddOrientOp().Set(_quat(R))
    return x


def _body(stage, path: str, pos, R, inertia):
    from pxr import Gf, UsdPhysics

    prim = _xform(stage, path, pos, R).GetPrim()
    UsdPhysics.RigidBodyAPI.Apply(prim)
    mass = UsdPhysics.MassAPI.Apply(prim)
    moments, axes = _principal(inertia)
    mass.CreateMassAttr(float(inertia.mass_kg))
    mass.CreateCenterOfMassAttr(Gf.Vec3f(*map(float, inertia.com_m)))
    mass.CreateDiagonalInertiaAttr(Gf.Vec3f(*map(float, moments)))
    mass.CreatePrincipalAxesAttr(_quat(axes))
    return prim


def _joint(stage, path: str, body0: str, body1: str, pos, R):
    from pxr import Gf, Sdf, UsdPhysics

    j = UsdPhysics.RevoluteJoint.Define(stage, path)
    j.CreateBody0Rel().SetTargets([Sdf.Path(body0)])
    j.CreateBody1Rel().SetTargets([Sdf.Path(body1)])
    j.CreateAxisAttr("Z")
    j.CreateLocalPos0Attr(Gf.Vec3f(*map(float, pos)))
    j.CreateLocalRot0Attr(_quat(R))
    j.CreateLocalPos1Attr(Gf.Vec3f(0, 0, 0))
    j.CreateLocalRot1Attr(Gf.Quatf(1, 0, 0, 0))
    return j


HUB_VISUAL = "wheel_hub_visual.usdc"  # beside base.usda: the wheel's fixed parts, drawn, not colliding


def hub_visual_usdc(d: BaseDescription) -> bytes:
    """The wheel's hub, brackets, axles and pins as one mesh (the MJCF's `wheel_hub`), in the
    wheel's frame, metres: a binary layer each wheel of base.usda loads as a payload, so that
    the text file stays small."""
    import os
    import tempfile

    from pxr import Usd, UsdGeom, Vt

    m = d.collision.hub_visual_m
    stage = Usd.Stage.CreateInMemory()
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    mesh = UsdGeom.Mesh.Define(stage, "/wheel_hub")
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.asarray(m.vertices, dtype=np.float32)))
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray([3] * len(m.faces)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.asarray(m.faces, dtype=np.int32).ravel()))
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)  # flat triangles, not a subdivision cage
    mesh.CreateDisplayColorAttr([(0.75, 0.76, 0.78)])
    stage.SetDefaultPrim(mesh.GetPrim())
    with tempfile.TemporaryDirectory() as tmp:  # a crate layer is written to a file only
        path = os.path.join(tmp, HUB_VISUAL)
        stage.GetRootLayer().Export(path)
        with open(path, "rb") as f:
            return f.read()


PHYSX_HULL_VERTICES_MOST = 255  # PhysX cooks a convex hull of at most this many vertices (its GPU pipeline: 64)


def _physx_hull_limit(prim, vertices: int) -> None:
    """PhysX keeps a hull's first 64 vertices unless told more: ask for as many as it cooks
    (PhysxSchema's PhysxConvexHullCollisionAPI, written by name: usd-core has no PhysxSchema)."""
    from pxr import Sdf

    prim.AddAppliedSchema("PhysxConvexHullCollisionAPI")
    prim.CreateAttribute("physxConvexHullCollision:hullVertexLimit", Sdf.ValueTypeNames.Int).Set(
        int(min(vertices, PHYSX_HULL_VERTICES_MOST)))


def _physx_scene(prim, d: BaseDescription) -> None:
    """PhysX's solver as the model was made for (PhysxSceneAPI, by name): MuJoCo's step, so that
    a roller hands over in as many steps (PhysX steps 60 times a second unless told), and the
    TGS solver, PhysX's for jointed bodies of very different masses (rollers of grams on a
    robot of tens of kilograms)."""
    from pxr import Sdf

    prim.AddAppliedSchema("PhysxSceneAPI")
    prim.CreateAttribute("physxScene:timeStepsPerSecond", Sdf.ValueTypeNames.UInt).Set(
        int(round(1.0 / d.contact.timestep_s)))
    prim.CreateAttribute("physxScene:solverType", Sdf.ValueTypeNames.Token).Set("TGS")


def drive_gain(d: BaseDescription) -> float:
    """N m s/rad: the velocity drive J / tau whose first-order rise to 80 % takes PI_RISE_S."""
    return d.drive.inertia * math.log(5) / PI_RISE_S


def _wheel_drive(stage, path: str, chassis: str, hub: str, pos, R, d: BaseDescription) -> None:
    """A wheel's revolute joint from the chassis to its hub, with its velocity drive (targets
    in deg/s and the gain per degree, as UsdPhysics states angles)."""
    from pxr import UsdPhysics

    j = _joint(stage, path, chassis, hub, pos, R)
    drive = UsdPhysics.DriveAPI.Apply(j.GetPrim(), "angular")
    drive.CreateTypeAttr("force")
    drive.CreateStiffnessAttr(0.0)
    drive.CreateDampingAttr(float(drive_gain(d) * math.pi / 180))
    drive.CreateTargetVelocityAttr(0.0)
    drive.CreateMaxForceAttr(float(d.drive.max_torque))


def _roller_kit(stage, root: str, d: BaseDescription):
    """What every roller of a stage shares: each kind's hull once, in a class prim the rollers
    reference; the covers' physics material; the collision group that keeps one wheel's
    rollers from colliding with each other.  Returns (material, the group's includes)."""
    from pxr import UsdGeom, UsdPhysics, UsdShade, Vt

    # each roller hull once, in a class prim the rollers reference
    for kind, c in d.collision.rollers.items():
        proto = stage.CreateClassPrim(f"/_hulls/roller_{kind}")
        mesh = UsdGeom.Mesh.Define(stage, proto.GetPath().AppendChild("hull"))
        mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.asarray(c.hull_m.vertices, dtype=np.float32)))
        mesh.CreateFaceVertexCountsAttr(Vt.IntArray([3] * len(c.hull_m.faces)))
        mesh.CreateFaceVertexIndicesAttr(Vt.IntArray(np.asarray(c.hull_m.faces, dtype=np.int32).ravel().tolist()))
        mesh.CreateDisplayColorAttr([(0.85, 0.45, 0.2)])
        UsdPhysics.CollisionAPI.Apply(mesh.GetPrim())
        UsdPhysics.MeshCollisionAPI.Apply(mesh.GetPrim()).CreateApproximationAttr(UsdPhysics.Tokens.convexHull)
        _physx_hull_limit(mesh.GetPrim(), len(c.hull_m.vertices))

    cover = UsdShade.Material.Define(stage, f"{root}/materials/cover")
    pm = UsdPhysics.MaterialAPI.Apply(cover.GetPrim())
    pm.CreateStaticFrictionAttr(float(d.friction))
    pm.CreateDynamicFrictionAttr(float(d.friction))
    pm.CreateRestitutionAttr(0.0)
    rollers_group = UsdPhysics.CollisionGroup.Define(stage, f"{root}/collision_groups/rollers")
    rollers_group.CreateFilteredGroupsRel().SetTargets([rollers_group.GetPath()])  # not with each other
    members = rollers_group.GetCollidersCollectionAPI().CreateIncludesRel()
    return cover, members


def _colliders(stage, prim, d: BaseDescription, kind: str, cover, members) -> None:
    """A roller's hull (referenced from its class prim) and what it collides by
    (`omniwheel.sim.shapes`): the hull itself, or a capsule or spheres on its axis with the
    hull drawn but not colliding; each collider bound to the covers' material and kept in the
    rollers' collision group."""
    from pxr import Gf, Sdf, UsdGeom, UsdPhysics, UsdShade

    hull = stage.DefinePrim(prim.GetPath().AppendChild("hull"))
    hull.GetReferences().AddInternalReference(Sdf.Path(f"/_hulls/roller_{kind}/hull"))
    colliders = []
    for k, s in enumerate(collision_shapes(d, kind)):
        if s.kind == "hull":
            colliders.append(hull)
            continue
        if s.kind == "capsule":
            shape = UsdGeom.Capsule.Define(stage, prim.GetPath().AppendChild("capsule"))
            shape.CreateRadiusAttr(float(s.radius_m))
            shape.CreateHeightAttr(float(2 * s.half_length_m))
            shape.CreateAxisAttr("Z")
        else:
            shape = UsdGeom.Sphere.Define(stage, prim.GetPath().AppendChild(f"sphere_{k}"))
            shape.CreateRadiusAttr(float(s.radius_m))
            shape.AddTranslateOp().Set(Gf.Vec3d(0.0, 0.0, float(s.z_m)))
        UsdGeom.Imageable(shape).CreatePurposeAttr(UsdGeom.Tokens.guide)  # a collider, not drawn
        UsdPhysics.CollisionAPI.Apply(shape.GetPrim())
        colliders.append(shape.GetPrim())
    if hull not in colliders:  # drawn only
        UsdPhysics.CollisionAPI.Apply(hull).CreateCollisionEnabledAttr(False)
    for c in colliders:
        UsdShade.MaterialBindingAPI.Apply(c).Bind(cover, UsdShade.Tokens.weakerThanDescendants, "physics")
        members.AddTarget(c.GetPath())


def base_stage(d: BaseDescription):
    from pxr import Usd, UsdGeom, UsdPhysics

    # the hub's drawing is a payload, left unloaded here: resolved beside base.usda by its reader
    stage = Usd.Stage.CreateInMemory(load=Usd.Stage.LoadNone)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    UsdPhysics.SetStageKilogramsPerUnit(stage, 1.0)
    root = f"/{d.name}"
    robot = UsdGeom.Xform.Define(stage, root)
    stage.SetDefaultPrim(robot.GetPrim())
    UsdPhysics.ArticulationRootAPI.Apply(robot.GetPrim())

    cover, members = _roller_kit(stage, root, d)

    eye = np.eye(3)
    base = f"{root}/base_link"
    _body(stage, base, (0, 0, 0), eye, d.body)
    chassis = UsdGeom.Cylinder.Define(stage, f"{base}/chassis")
    chassis.CreateRadiusAttr(float(d.body_radius_m))
    chassis.CreateHeightAttr(0.02)
    chassis.CreateAxisAttr("Z")
    chassis.AddTranslateOp().Set((0.0, 0.0, d.chassis_z_m))
    UsdPhysics.CollisionAPI.Apply(chassis.GetPrim())

    for w in d.wheels:
        wheel = f"{root}/{w.name}"
        _body(stage, wheel, w.pos_m, w.rotation, d.collision.hub_inertia)
        stage.DefinePrim(f"{wheel}/hub_visual").GetPayloads().AddPayload(f"./{HUB_VISUAL}")
        _wheel_drive(stage, f"{root}/joints/{w.name}_joint", base, wheel, w.pos_m, w.rotation, d)
        for r in d.rollers:
            name = f"{w.name}_{r.name}"
            # the roller's pose in the robot frame
            pos = np.asarray(w.pos_m) + w.rotation @ np.asarray(r.pos_m)
            prim = _body(stage, f"{root}/{name}", pos, w.rotation @ r.rotation, d.collision.rollers[r.kind].inertia)
            _colliders(stage, prim, d, r.kind, cover, members)
            _joint(stage, f"{root}/joints/{name}_joint", wheel, prim.GetPath().pathString, r.pos_m, r.rotation)
    return stage


def _new_stage():
    from pxr import Usd, UsdGeom, UsdPhysics

    stage = Usd.Stage.CreateInMemory(load=Usd.Stage.LoadNone)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    UsdPhysics.SetStageKilogramsPerUnit(stage, 1.0)
    return stage


WHEEL_ASSET = "wheel.usda"  # one wheel, to be referenced: its prim is the layer's default
WHEEL_PRIM = "omniwheel_wheel"


def wheel_usda(d: BaseDescription) -> str:
    """One wheel as an asset to reference under a robot's prim, placed by that prim's
    transform: the hub's rigid body (`hub`, its drawing a payload as the base's), every
    roller's body and its revolute joint to the hub, the covers' material and the group
    that keeps the wheel's rollers from colliding with each other.  The drive joint is the
    robot's to author, from its chassis to `<prim>/hub` (the example robot does)."""
    from pxr import UsdGeom

    stage = _new_stage()
    root = f"/{WHEEL_PRIM}"
    wheel = UsdGeom.Xform.Define(stage, root)
    stage.SetDefaultPrim(wheel.GetPrim())
    cover, members = _roller_kit(stage, root, d)
    eye = np.eye(3)
    hub = f"{root}/hub"
    _body(stage, hub, (0, 0, 0), eye, d.collision.hub_inertia)
    stage.DefinePrim(f"{hub}/hub_visual").GetPayloads().AddPayload(f"./{HUB_VISUAL}")
    for r in d.rollers:
        prim = _body(stage, f"{root}/{r.name}", r.pos_m, r.rotation, d.collision.rollers[r.kind].inertia)
        _colliders(stage, prim, d, r.kind, cover, members)
        _joint(stage, f"{root}/joints/{r.name}_joint", hub, prim.GetPath().pathString, r.pos_m, r.rotation)
    return stage.GetRootLayer().ExportToString()


EXAMPLE_USD = "example_four_wheel_robot.usda"


def example_usda(d: BaseDescription) -> str:
    """A robot of the user's own: a box chassis and four wheels that reference `wheel.usda`,
    each placed by its prim's transform and driven by a joint of the robot's from the chassis
    to the wheel's hub (`omniwheel.sim.model.example_mounts`, as the example URDF places them)."""
    from pxr import Gf, Sdf, UsdGeom, UsdPhysics

    stage = _new_stage()
    root = "/four_omniwheel_robot"
    robot = UsdGeom.Xform.Define(stage, root)
    stage.SetDefaultPrim(robot.GetPrim())
    UsdPhysics.ArticulationRootAPI.Apply(robot.GetPrim())
    base = f"{root}/base_link"
    chassis = example_chassis(d)
    mass, side, z = chassis.mass_kg, chassis.size_m[0], chassis.centre_z_m
    prim = _xform(stage, base, (0, 0, 0), np.eye(3)).GetPrim()
    UsdPhysics.RigidBodyAPI.Apply(prim)
    UsdPhysics.MassAPI.Apply(prim).CreateMassAttr(mass)
    box = UsdGeom.Cube.Define(stage, f"{base}/chassis")
    box.CreateSizeAttr(1.0)
    box.AddTranslateOp().Set(Gf.Vec3d(0.0, 0.0, float(z)))
    box.AddScaleOp().Set(Gf.Vec3f(float(side), float(side), float(chassis.size_m[2])))
    UsdPhysics.CollisionAPI.Apply(box.GetPrim())
    for w in example_mounts(d):
        _xform(stage, f"{root}/{w.name}", w.pos_m, w.rotation)
        _wheel_drive(stage, f"{root}/joints/{w.name}_joint", base, f"{root}/{w.name}/hub", w.pos_m, w.rotation, d)
    # the references go on a copy of the layer that no stage composes: the asset is resolved
    # beside the file by its reader, not here
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.ImportFromString(stage.GetRootLayer().ExportToString())
    for w in example_mounts(d):
        layer.GetPrimAtPath(f"{root}/{w.name}").referenceList.Prepend(Sdf.Reference(f"./{WHEEL_ASSET}"))
    return layer.ExportToString()


def base_usda(d: BaseDescription) -> str:
    stage = base_stage(d)  # held: the layer lives as long as its stage
    return stage.GetRootLayer().ExportToString()


def scene_usda(d: BaseDescription) -> str:
    """The robot (base.usda, as a payload) standing on a floor under gravity."""
    from pxr import Gf, Usd, UsdGeom, UsdPhysics, UsdShade

    stage = Usd.Stage.CreateInMemory(load=Usd.Stage.LoadNone)  # the payload is resolved by the reader
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    UsdPhysics.SetStageKilogramsPerUnit(stage, 1.0)
    world = UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(world.GetPrim())
    scene = UsdPhysics.Scene.Define(stage, "/World/physics")
    scene.CreateGravityDirectionAttr(Gf.Vec3f(0, 0, -1))
    scene.CreateGravityMagnitudeAttr(9.81)
    _physx_scene(scene.GetPrim(), d)
    floor = UsdGeom.Plane.Define(stage, "/World/floor")
    floor.CreateAxisAttr("Z")
    floor.CreateWidthAttr(20.0)
    floor.CreateLengthAttr(20.0)
    UsdPhysics.CollisionAPI.Apply(floor.GetPrim())
    mat = UsdShade.Material.Define(stage, "/World/floor_material")
    pm = UsdPhysics.MaterialAPI.Apply(mat.GetPrim())
    pm.CreateStaticFrictionAttr(float(d.friction))
    pm.CreateDynamicFrictionAttr(float(d.friction))
    UsdShade.MaterialBindingAPI.Apply(floor.GetPrim()).Bind(mat, UsdShade.Tokens.weakerThanDescendants,
                                                            "physics")
    robot = UsdGeom.Xform.Define(stage, f"/World/{d.name}")
    robot.GetPrim().GetPayloads().AddPayload("base.usda")
    robot.AddTranslateOp().Set(Gf.Vec3d(0, 0, float(d.rest_height_m)))
    return stage.GetRootLayer().ExportToString()

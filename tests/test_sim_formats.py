"""The robot-stack formats (ROS 2 package, Gazebo model, OpenUSD) read back by
their own clients where they install (check_urdf, xacro, libsdformat, pxr), and
compared with the MuJoCo model as a second method."""

import math
import os
import shlex
import shutil
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

NAME = "omniwheel_apr_base"
PKG = f"{NAME}_description"


@pytest.fixture(scope="module")
def sim(default_out):
    return default_out / "sim"


@pytest.fixture(scope="module")
def package(sim):
    return sim / "ros2" / PKG


@pytest.fixture(scope="module")
def mj(sim):
    model = mujoco.MjModel.from_xml_path(str(sim / "scene.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    mujoco.mj_kinematics(model, data)
    return model, data


def _check_urdf(path):
    exe = shutil.which("check_urdf")
    if exe is None:
        pytest.skip("check_urdf is not installed (Debian: liburdfdom-tools)")
    run = subprocess.run([exe, str(path)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    return run.stdout


@pytest.mark.parametrize("which", ["plain", "package"])
def test_check_urdf_reads_both_urdfs(sim, package, which):
    path = sim / "base.urdf" if which == "plain" else package / "urdf" / f"{NAME}.urdf"
    out = _check_urdf(path)
    assert "Successfully Parsed XML" in out and "root Link: base_link has 3 child(ren)" in out


def test_the_package_is_complete_and_its_meshes_are_package_uris(package):
    root = ET.parse(package / "package.xml").getroot()
    assert root.get("format") == "3" and root.findtext("name") == PKG
    assert root.findtext("buildtool_depend") == "ament_cmake"
    runs = {e.text for e in root.findall("exec_depend")}
    assert {"omni_wheel_drive_controller", "joint_state_broadcaster", "gz_ros2_control", "xacro"} <= runs
    cmake = (package / "CMakeLists.txt").read_text()
    assert f"project({PKG}" in cmake
    for folder in ("config", "launch", "meshes", "urdf"):
        assert folder in cmake and (package / folder).is_dir()
    urdf = ET.parse(package / "urdf" / f"{NAME}.urdf").getroot()
    uris = [m.get("filename") for m in urdf.iter("mesh")]
    assert len(uris) == 3 + 2 * 42
    for uri in uris:
        assert uri.startswith(f"package://{PKG}/meshes/")
        assert (package / uri.removeprefix(f"package://{PKG}/")).is_file()
    for launch in ("display", "gazebo"):
        src = (package / "launch" / f"{launch}.launch.py").read_text()
        compile(src, f"{launch}.launch.py", "exec")  # valid Python
        assert "def generate_launch_description" in src and f'"{NAME}.urdf"' in src



def test_the_package_readme_drives_the_controller_with_stamped_twists(package):
    """omni_wheel_drive_controller subscribes to geometry_msgs/TwistStamped (ros2_controllers'
    userdoc: "stamped Twist messages"): a plain Twist on its cmd_vel does nothing."""
    text = (package / "README.md").read_text()
    assert "a Twist on" not in text
    (cmd,) = [line for line in text.replace("\\\n", " ").splitlines() if "ros2 topic pub" in line]
    topic, kind, message = shlex.split(cmd.strip())[5:8]
    assert topic == "/omni_wheel_drive_controller/cmd_vel" and kind == "geometry_msgs/msg/TwistStamped"
    msg = yaml.safe_load(message)
    assert set(msg) == {"header", "twist"} and msg["twist"]["linear"]["x"] > 0

def test_the_ros2_control_block_drives_the_wheels_and_reports_every_joint(package):
    urdf = ET.parse(package / "urdf" / f"{NAME}.urdf").getroot()
    (block,) = urdf.findall("ros2_control")
    assert block.find("hardware/plugin").text == "gz_ros2_control/GazeboSimSystem"
    joints = {j.get("name"): j for j in block.findall("joint")}
    urdf_joints = {j.get("name") for j in urdf.findall("joint")}
    assert set(joints) == urdf_joints and len(joints) == 45
    commanded = {n for n, j in joints.items() if j.findall("command_interface")}
    assert commanded == {"wheel_1_joint", "wheel_2_joint", "wheel_3_joint"}
    for n in commanded:
        assert [c.get("name") for c in joints[n].findall("command_interface")] == ["velocity"]
    plugin = urdf.find("gazebo/plugin")
    assert plugin.get("filename") == "gz_ros2_control-system"
    assert plugin.findtext("parameters") == f"$(find {PKG})/config/controllers.yaml"


def test_the_controllers_yaml_runs_the_drive_and_the_broadcaster_on_sim_time(package):
    doc = yaml.safe_load((package / "config" / "controllers.yaml").read_text())
    cm = doc["controller_manager"]["ros__parameters"]
    assert cm["use_sim_time"] is True
    assert cm["joint_state_broadcaster"]["type"] == "joint_state_broadcaster/JointStateBroadcaster"
    assert cm["omni_wheel_drive_controller"]["type"] == "omni_wheel_drive_controller/OmniWheelDriveController"
    p = doc["omni_wheel_drive_controller"]["ros__parameters"]
    assert p["use_sim_time"] is True and p["base_frame_id"] == "base_link"
    assert p["wheel_names"] == ["wheel_1_joint", "wheel_3_joint", "wheel_2_joint"]  # anticlockwise from +60 deg


@pytest.fixture(scope="module")
def xacro(package, tmp_path_factory):
    """xacro as the launch files run it: $(find) answered by an ament index laid out as colcon
    installs one (ament_index_python is ROS's; a stub of its one function here).  Returns
    run(file, *args) -> the expanded XML text, and the install prefix."""
    pytest.importorskip("xacro")
    exe = shutil.which("xacro", path=str(Path(sys.executable).parent)) or shutil.which("xacro")
    if exe is None:
        pytest.skip("the xacro command is not installed")
    tmp_path = tmp_path_factory.mktemp("xacro")
    prefix = tmp_path / "install"
    (prefix / "share" / "ament_index" / "resource_index" / "packages").mkdir(parents=True)
    (prefix / "share" / "ament_index" / "resource_index" / "packages" / PKG).write_text("")
    (prefix / "share" / PKG).symlink_to(package)
    stub = tmp_path / "stub" / "ament_index_python"
    stub.mkdir(parents=True)
    (stub / "__init__.py").write_text("")
    (stub / "packages.py").write_text(textwrap.dedent('''
        import os

        class PackageNotFoundError(KeyError):
            pass

        def get_package_share_directory(name):
            for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
                if os.path.isfile(os.path.join(prefix, "share", "ament_index", "resource_index", "packages", name)):
                    return os.path.join(prefix, "share", name)
            raise PackageNotFoundError(name)
    '''))
    env = {**os.environ, "AMENT_PREFIX_PATH": str(prefix), "PYTHONPATH": str(stub.parent)}

    def expand(path: Path, *args: str) -> str:
        run = subprocess.run([exe, str(path), *args], capture_output=True, text=True, env=env)
        assert run.returncode == 0, run.stderr
        return run.stdout

    return expand, prefix


def test_xacro_expands_the_urdf_as_the_launch_files_do(package, xacro):
    expand, prefix = xacro
    expanded = ET.fromstring(expand(package / "urdf" / f"{NAME}.urdf"))
    params = expanded.find("gazebo/plugin/parameters").text
    assert params == str(prefix / "share" / PKG / "config" / "controllers.yaml") and os.path.isfile(params)
    assert len(expanded.findall("link")) == 46 and len(expanded.findall("joint")) == 45


def _described(root: ET.Element) -> dict:
    """Every link and joint of a URDF, and its ros2_control joints' interfaces, as comparable values."""
    def numbers(text):
        return tuple(round(float(v), 9) for v in text.split())

    links = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        links[link.get("name")] = None if inertial is None else (
            numbers(inertial.find("origin").get("xyz")), float(inertial.find("mass").get("value")),
            tuple(sorted(inertial.find("inertia").attrib.items())),
            tuple(m.get("filename") for m in link.iter("mesh")))
    joints = {}
    for j in root.findall("joint"):
        o = j.find("origin")
        dyn = j.find("dynamics")
        joints[j.get("name")] = (j.get("type"), j.find("parent").get("link"), j.find("child").get("link"),
                                 numbers(o.get("xyz")), numbers(o.get("rpy")), j.find("axis").get("xyz"),
                                 None if dyn is None else tuple(sorted(dyn.attrib.items())))
    control = {j.get("name"): tuple((i.tag, i.get("name"), tuple((q.get("name"), float(q.text)) for q in i))
                                    for i in j)
               for b in root.findall("ros2_control") for j in b.findall("joint")}
    friction = {g.get("reference"): (g.findtext("mu1"), g.findtext("mu2")) for g in root.findall("gazebo")
                if g.get("reference")}
    return {"links": links, "joints": joints, "control": control, "friction": friction}


def test_the_base_through_the_wheel_macro_is_the_base(package, xacro):
    """urdf/<robot>.urdf.xacro builds the base from omniwheel_wheel.xacro's macros: expanded,
    every link, joint, inertia, mesh, dynamics, friction and ros2_control interface is the
    shipped URDF's; `use_mock_hardware:=true` swaps Gazebo's system for ros2_control's mock
    and drops the Gazebo plugin, as the ros2_control demos do."""
    expand, _ = xacro
    shipped = ET.parse(package / "urdf" / f"{NAME}.urdf").getroot()
    made = ET.fromstring(expand(package / "urdf" / f"{NAME}.urdf.xacro"))
    assert _described(made) == _described(shipped)
    assert made.find("ros2_control/hardware/plugin").text == "gz_ros2_control/GazeboSimSystem"
    assert made.find("gazebo/plugin").get("filename") == "gz_ros2_control-system"
    mock = ET.fromstring(expand(package / "urdf" / f"{NAME}.urdf.xacro", "use_mock_hardware:=true"))
    assert mock.find("ros2_control/hardware/plugin").text == "mock_components/GenericSystem"
    assert mock.find("gazebo/plugin") is None
    assert _described(mock)["joints"] == _described(shipped)["joints"]


@pytest.fixture(scope="module")
def four_wheels(package, xacro, tmp_path_factory):
    """The example robot of the user's own, four of the wheels on a box, expanded with its
    meshes from the package's folder (a path MuJoCo and libsdformat read without ROS)."""
    expand, _ = xacro
    path = tmp_path_factory.mktemp("four") / "four_omniwheel_robot.urdf"
    path.write_text(expand(package / "urdf" / "example_four_wheel_robot.urdf.xacro",
                           f"mesh_dir:={package / 'meshes'}/"))
    return path


def test_a_four_wheel_robot_of_the_users_own_passes_check_urdf_and_loads_in_mujoco(four_wheels):
    out = _check_urdf(four_wheels)
    assert "root Link: base_link has 4 child(ren)" in out
    model = mujoco.MjModel.from_xml_path(str(four_wheels))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    assert model.njnt == 4 + 4 * 14
    for k in range(4):  # each wheel's axis points out from the chassis's centre, at 45 deg and every 90 after
        j = model.joint(f"wheel_{k + 1}_joint")
        body = model.jnt_bodyid[j.id]
        axis = data.xmat[body].reshape(3, 3) @ model.jnt_axis[j.id]
        centre = data.xpos[body]
        a = math.radians(45 + 90 * k)
        np.testing.assert_allclose(axis, [math.cos(a), math.sin(a), 0], atol=1e-9)
        np.testing.assert_allclose(centre[:2] / np.linalg.norm(centre[:2]), [math.cos(a), math.sin(a)], atol=1e-9)
    for k in range(4):  # a wheel's rollers are the base's: same hulls, same places round the hub
        hub = model.body(f"wheel_{k + 1}").id
        rollers = [b for b in range(model.nbody) if model.body_parentid[b] == hub]
        assert len(rollers) == 14


@pytest.fixture(scope="module")
def sdf_checker(tmp_path_factory):
    """A few lines of C++ on libsdformat, the parser Gazebo itself uses."""
    cxx, pkgconfig = shutil.which("c++"), shutil.which("pkg-config")
    if not (cxx and pkgconfig):
        pytest.skip("no C++ compiler or pkg-config to build the libsdformat check")
    versions = [f"sdformat{v}" for v in range(16, 8, -1)]
    lib = next((v for v in versions if subprocess.run([pkgconfig, "--exists", v]).returncode == 0), None)
    if lib is None:
        pytest.skip("libsdformat is not installed (Debian: libsdformat-dev)")
    work = tmp_path_factory.mktemp("sdformat")
    (work / "check.cc").write_text(textwrap.dedent("""
        #include <sdf/sdf.hh>
        #include <iostream>
        int main(int argc, char** argv) {
          sdf::Root root;
          sdf::Errors errors = root.Load(argv[1]);
          for (const auto& e : errors) std::cerr << e << std::endl;
          if (!errors.empty() || root.Model() == nullptr) return 1;
          std::cout << root.Model()->Name() << " " << root.Model()->LinkCount() << " "
                    << root.Model()->JointCount() << std::endl;
          return 0;
        }
    """))
    flags = subprocess.run([pkgconfig, "--cflags", "--libs", lib], capture_output=True, text=True).stdout.split()
    subprocess.run([cxx, str(work / "check.cc"), "-o", str(work / "check"), *flags], check=True)
    return work / "check"


@pytest.mark.parametrize("which", ["base.sdf", f"gazebo/{NAME}/model.sdf"])
def test_libsdformat_loads_the_sdf_without_errors(sim, sdf_checker, which):
    run = subprocess.run([str(sdf_checker), str(sim / which)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == [NAME, "46", "45"]


def test_libsdformat_loads_the_four_wheel_robot_of_the_users_own(four_wheels, sdf_checker):
    run = subprocess.run([str(sdf_checker), str(four_wheels)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["four_omniwheel_robot", str(1 + 4 * 15), str(4 * 15)]


def test_the_gazebo_model_folder_and_its_drive_plugins(sim, mj):
    folder = sim / "gazebo" / NAME
    config = ET.parse(folder / "model.config").getroot()
    assert config.findtext("name") == NAME
    assert config.find("sdf").get("version") == "1.9" and (folder / config.findtext("sdf")).is_file()
    model = ET.parse(folder / "model.sdf").getroot().find("model")
    uris = [u.text for u in model.iter("uri")]
    assert len(uris) == 3 + 2 * 42
    for uri in uris:
        assert uri.startswith(f"model://{NAME}/") and (folder / uri.removeprefix(f"model://{NAME}/")).is_file()
    plugins = {}
    for p in model.findall("plugin"):
        plugins.setdefault(p.get("name"), []).append(p)
    controllers = plugins["gz::sim::systems::JointController"]
    assert sorted(p.findtext("joint_name") for p in controllers) == ["wheel_1_joint", "wheel_2_joint",
                                                                    "wheel_3_joint"]
    m, _ = mj
    act = m.actuator("wheel_1_motor")
    for p in controllers:  # the same PI as the MJCF actuators, as force commands
        assert p.findtext("use_force_commands") == "true"
        assert float(p.findtext("i_gain")) == pytest.approx(act.gainprm[0], rel=1e-6)
        assert float(p.findtext("cmd_max")) == pytest.approx(act.forcerange[1], rel=1e-6)
    assert "gz::sim::systems::JointStatePublisher" in plugins and "gz::sim::systems::OdometryPublisher" in plugins
    dyn = model.find("joint[@name='wheel_1_joint']/axis/dynamics")
    dof = m.joint("wheel_1_joint").dofadr[0]
    assert float(dyn.findtext("damping")) == pytest.approx(m.dof_damping[dof], rel=1e-6)
    assert float(dyn.findtext("friction")) == pytest.approx(m.dof_frictionloss[dof], rel=1e-6)


@pytest.fixture(scope="module")
def usd(sim):
    pxr = pytest.importorskip("pxr")
    from pxr import Usd

    return pxr, Usd.Stage.Open(str(sim / "usd" / "base.usda"))


def test_the_usd_stage_is_in_metres_z_up_with_every_body_and_joint(usd):
    (pxr, stage) = usd
    from pxr import UsdGeom, UsdPhysics

    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0 and UsdGeom.GetStageUpAxis(stage) == "Z"
    assert UsdPhysics.GetStageKilogramsPerUnit(stage) == 1.0
    root = stage.GetDefaultPrim()
    assert root.GetName() == NAME and root.HasAPI(UsdPhysics.ArticulationRootAPI)
    bodies = [p for p in stage.Traverse() if p.HasAPI(UsdPhysics.RigidBodyAPI)]
    joints = [UsdPhysics.RevoluteJoint(p) for p in stage.Traverse() if p.IsA(UsdPhysics.RevoluteJoint)]
    assert len(bodies) == 46 and len(joints) == 45
    driven = [j for j in joints if j.GetPrim().HasAPI(UsdPhysics.DriveAPI, "angular")]
    assert sorted(j.GetPrim().GetName() for j in driven) == ["wheel_1_joint", "wheel_2_joint", "wheel_3_joint"]
    hulls = [p for p in stage.Traverse() if p.HasAPI(UsdPhysics.MeshCollisionAPI)]
    assert len(hulls) == 42
    assert all(UsdPhysics.MeshCollisionAPI(p).GetApproximationAttr().Get() == "convexHull" for p in hulls)


def test_every_usd_wheel_draws_its_hub_brackets_and_axles_as_the_mjcf_does(usd, sim):
    """Each wheel references the binary layer beside base.usda: one mesh, no collider, whose
    points are the MJCF's wheel_hub mesh (the STL's extent and faces), in the wheel's own frame
    (whose pose the next tests hold to MuJoCo's)."""
    (pxr, stage) = usd
    import trimesh
    from pxr import Usd, UsdGeom, UsdPhysics

    stl = trimesh.load(sim / "meshes" / "wheel_hub_visual.stl", force="mesh", process=False)
    for name in ("wheel_1", "wheel_2", "wheel_3"):
        prim = stage.GetPrimAtPath(f"/{NAME}/{name}/hub_visual")
        assert prim.IsValid() and prim.GetTypeName() == "Mesh"
        assert not prim.HasAPI(UsdPhysics.CollisionAPI)
        points = np.array(prim.GetAttribute("points").Get(), dtype=float)
        assert len(points) and np.allclose(points.min(axis=0), stl.vertices.min(axis=0), atol=1e-6)
        assert np.allclose(points.max(axis=0), stl.vertices.max(axis=0), atol=1e-6)
        counts = np.array(prim.GetAttribute("faceVertexCounts").Get())
        assert len(counts) == len(stl.faces) and (counts == 3).all()
        # in the wheel's frame: the local transform is the identity
        xf = UsdGeom.Xformable(prim).GetLocalTransformation(Usd.TimeCode.Default())
        assert np.allclose(np.array(xf), np.eye(4))


def test_the_usd_hulls_ask_physx_for_as_many_vertices_as_it_cooks(usd):
    """PhysX keeps 64 of a hull's vertices unless its PhysxConvexHullCollisionAPI asks for
    more, and cooks at most 255: each written hull (every roller references one) asks for 255."""
    (pxr, stage) = usd
    protos = [mesh for kind in stage.GetPrimAtPath("/_hulls").GetAllChildren() for mesh in kind.GetAllChildren()
              if mesh.GetTypeName() == "Mesh"]
    assert len(protos) == 2
    for p in protos:
        assert "PhysxConvexHullCollisionAPI" in p.GetMetadata("apiSchemas").GetAddedOrExplicitItems()
        points = len(p.GetAttribute("points").Get())
        assert points > 255 and p.GetAttribute("physxConvexHullCollision:hullVertexLimit").Get() == 255


def test_the_usd_masses_poses_and_drives_are_the_mjcf_s(usd, mj):
    """Every body's mass, centre of mass and principal moments, and its pose in the
    robot frame, against MuJoCo's compiled model at the rest keyframe."""
    (pxr, stage) = usd
    from pxr import Usd, UsdGeom, UsdPhysics

    m, d = mj
    base = m.body("base_link").id
    Rb, pb = d.xmat[base].reshape(3, 3), d.xpos[base]
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    for p in stage.Traverse():
        if not p.HasAPI(UsdPhysics.RigidBodyAPI):
            continue
        b = m.body(p.GetName()).id
        mass = UsdPhysics.MassAPI(p)
        assert mass.GetMassAttr().Get() == pytest.approx(m.body_mass[b], rel=1e-6)
        assert sorted(mass.GetDiagonalInertiaAttr().Get()) == pytest.approx(sorted(m.body_inertia[b]), rel=1e-4)
        # USD matrices act on row vectors: the translation is the last row
        T = np.array(cache.GetLocalToWorldTransform(p))
        pos_robot = Rb.T @ (d.xpos[b] - pb)
        assert T[3, :3] == pytest.approx(pos_robot, abs=1e-6)
        R_usd = T[:3, :3].T
        assert R_usd == pytest.approx(Rb.T @ d.xmat[b].reshape(3, 3), abs=1e-6)
        com = np.array(mass.GetCenterOfMassAttr().Get())
        assert Rb.T @ (d.xipos[b] - pb) == pytest.approx(R_usd @ com + T[3, :3], abs=1e-6)
    drive = UsdPhysics.DriveAPI(stage.GetPrimAtPath(f"/{NAME}/joints/wheel_1_joint"), "angular")
    assert drive.GetMaxForceAttr().Get() == pytest.approx(m.actuator("wheel_1_motor").forcerange[1], rel=1e-6)
    assert drive.GetStiffnessAttr().Get() == 0.0 and drive.GetTargetVelocityAttr().Get() == 0.0


def test_the_usd_drive_rises_as_the_pi_loop_does(usd, default_build):
    """A velocity drive of gain D on the inertia J a wheel drives rises to 80 % in
    ln 5 J / D: that is the PI's rise in the one-wheel model (UsdPhysics states D per degree)."""
    (pxr, stage) = usd
    from pxr import UsdPhysics

    from omniwheel.sim.motor import fitted_drive, rise_time, step_response

    s = default_build.spec
    d = fitted_drive(s.base.robot_mass, default_build.report.vibration.rolling_radius_mean_mm * 1e-3,
                     s.sim.friction, wheel_spin_inertia=default_build.assembly.mass_properties().inertia_kg_m2[2][2])
    pi = step_response(d, target_rpm=30.0, seconds=4.0)
    drive = UsdPhysics.DriveAPI(stage.GetPrimAtPath(f"/{NAME}/joints/wheel_1_joint"), "angular")
    gain = drive.GetDampingAttr().Get() * 180 / math.pi  # N m s / rad
    assert math.log(5) * d.inertia / gain == pytest.approx(rise_time(pi.t, pi.rpm), rel=0.03)


def test_the_usd_scene_puts_the_robot_on_a_floor_under_gravity(sim):
    pytest.importorskip("pxr")
    from pxr import Usd, UsdPhysics

    stage = Usd.Stage.Open(str(sim / "usd" / "scene.usda"))
    scenes = [p for p in stage.Traverse() if p.IsA(UsdPhysics.Scene)]
    assert len(scenes) == 1
    s = UsdPhysics.Scene(scenes[0])
    assert s.GetGravityMagnitudeAttr().Get() == pytest.approx(9.81) and tuple(s.GetGravityDirectionAttr().Get()) == (
        0, 0, -1)
    bodies = [p for p in stage.Traverse() if p.HasAPI(UsdPhysics.RigidBodyAPI)]
    assert len(bodies) == 46  # the payload is loaded
    assert stage.GetPrimAtPath("/World/floor").HasAPI(UsdPhysics.CollisionAPI)
    # PhysX steps as MuJoCo's model does (its contacts were made for that step), with its TGS solver
    import mujoco

    step = mujoco.MjModel.from_xml_path(str(sim / "scene.xml")).opt.timestep
    prim = scenes[0]
    assert "PhysxSceneAPI" in prim.GetMetadata("apiSchemas").GetAddedOrExplicitItems()
    assert prim.GetAttribute("physxScene:timeStepsPerSecond").Get() == round(1 / step)
    assert prim.GetAttribute("physxScene:solverType").Get() == "TGS"


def test_a_four_wheel_usd_robot_of_the_users_own_references_the_wheel_asset(sim, four_wheels):
    """usd/example_four_wheel_robot.usda places four references to usd/wheel.usda (a wheel
    asset, its prim the layer's default) by their prims' transforms and drives each hub
    from its chassis.  Composed by pxr, every body and joint is there, each joint's bodies
    resolve, and every roller stands where MuJoCo puts the same robot's URDF roller (the
    xacro example), a second composition of the same placements."""
    pytest.importorskip("pxr")
    from pxr import Gf, Usd, UsdGeom, UsdPhysics

    stage = Usd.Stage.Open(str(sim / "usd" / "example_four_wheel_robot.usda"))
    bodies = {p.GetPath().pathString: p for p in stage.Traverse() if p.HasAPI(UsdPhysics.RigidBodyAPI)}
    joints = [UsdPhysics.RevoluteJoint(p) for p in stage.Traverse() if p.IsA(UsdPhysics.RevoluteJoint)]
    assert len(bodies) == 1 + 4 * 15 and len(joints) == 4 + 4 * 14

    def world(path: str):
        return UsdGeom.Xformable(stage.GetPrimAtPath(path)).ComputeLocalToWorldTransform(Usd.TimeCode.Default())

    for j in joints:  # each joint's frame is the same point seen from both its bodies
        (b0,), (b1,) = j.GetBody0Rel().GetTargets(), j.GetBody1Rel().GetTargets()
        assert b0.pathString in bodies and b1.pathString in bodies, j.GetPath()
        p0 = world(b0.pathString).Transform(Gf.Vec3d(j.GetLocalPos0Attr().Get()))
        p1 = world(b1.pathString).Transform(Gf.Vec3d(j.GetLocalPos1Attr().Get()))
        assert (p0 - p1).GetLength() < 1e-6, j.GetPath()
    model = mujoco.MjModel.from_xml_path(str(four_wheels))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    compared = 0
    for k in range(1, 5):
        for b in range(model.nbody):
            name = model.body(b).name
            if not name.startswith(f"wheel_{k}_roller_"):
                continue
            path = f"/four_omniwheel_robot/wheel_{k}/{name.removeprefix(f'wheel_{k}_')}"
            at = world(path).ExtractTranslation()
            np.testing.assert_allclose(list(at), data.xpos[b], atol=1e-6)
            compared += 1
    assert compared == 4 * 14


def _contact_pairs(model, data, steps: int) -> set[tuple[str, str]]:
    def named(g):
        return model.geom(g).name or model.body(model.geom_bodyid[g]).name

    seen = set()
    for _ in range(steps):
        mujoco.mj_step(model, data)
        seen |= {tuple(sorted((named(c.geom1), named(c.geom2)))) for c in data.contact[:data.ncon]}
    return seen


def test_the_mjcf_robot_of_the_users_own_stands_on_its_rollers_alone(sim):
    """sim/example_four_wheel_robot.xml: a free box on four wheels, the meshes once. Over two
    seconds from rest it stands still, and the only contacts are rollers on the floor (the
    chassis box, which the wheels' rollers pass close to, is never touched)."""
    model = mujoco.MjModel.from_xml_path(str(sim / "example_four_wheel_robot.xml"))
    assert model.nmesh == 3 and model.nu == 4 and model.njnt == 1 + 4 * 15
    data = mujoco.MjData(model)
    pairs = _contact_pairs(model, data, int(2.0 / model.opt.timestep))
    assert pairs and all(a == "floor" and "_roller_" in b for a, b in pairs), pairs
    assert np.linalg.norm(data.qvel[:3]) < 1e-4 and abs(data.qpos[2] - model.qpos0[2]) < 1e-3


def test_the_mjcf_wheel_attaches_under_a_users_body_and_touches_only_an_opted_in_floor(sim):
    """sim/wheel.xml attached four times (MjSpec.attach, a prefix each) under a chassis of
    MuJoCo's default class that overlaps every wheel: the rollers touch the floor that opts
    in (contype 3) and nothing of the user's, and the wheels' classes keep their own names."""
    spec = mujoco.MjSpec.from_string(textwrap.dedent(f"""
        <mujoco>
          <compiler meshdir="{sim / 'meshes'}"/>
          <worldbody>
            <geom name="floor" type="plane" size="5 5 0.1" contype="3"/>
            <body name="chassis" pos="0 0 0.16"><freejoint/>
              <geom name="box" type="box" size="0.3 0.3 0.05" mass="8"/>
            </body>
          </worldbody>
        </mujoco>"""))
    wheel = mujoco.MjSpec.from_file(str(sim / "wheel.xml"))
    spec.copy_during_attach = True
    chassis = spec.body("chassis")
    for k, a in enumerate((0, 90, 180, 270)):
        c, s_ = math.cos(math.radians(a)), math.sin(math.radians(a))
        frame = chassis.add_frame(pos=[0.2 * c, 0.2 * s_, -0.01], xyaxes=[0, 0, 1, s_, -c, 0])
        spec.attach(wheel, frame=frame, prefix=f"w{k}_")
    model = spec.compile()
    assert model.njnt == 1 + 4 * 15 and model.joint("w0_wheel_joint").type == mujoco.mjtJoint.mjJNT_HINGE
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    box = model.geom("box")
    # the box reaches into every wheel: some roller geom lies within the box's half-sizes
    inside = [g for g in range(model.ngeom) if "_roller_" in model.body(model.geom_bodyid[g]).name
              and np.all(np.abs(data.geom_xmat[box.id].reshape(3, 3).T @ (data.geom_xpos[g] - data.geom_xpos[box.id]))
                         < model.geom_size[box.id])]
    assert {model.body(model.geom_bodyid[g]).name.split("_")[0] for g in inside} == {"w0", "w1", "w2", "w3"}
    pairs = _contact_pairs(model, data, 300)
    assert pairs and all(p[0] == "floor" and "_roller_" in p[1] for p in pairs), pairs


def _mujoco_shapes(model, body: str) -> list[tuple]:
    """A body's colliding geoms as (kind, radius, half-length, z) in its frame, from the compiled model."""
    b = model.body(body).id
    out = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != b or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        kind = {int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule", int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
                int(mujoco.mjtGeom.mjGEOM_MESH): "hull"}[int(model.geom_type[g])]
        size = model.geom_size[g]
        out.append((kind, 0.0 if kind == "hull" else size[0], size[1] if kind == "capsule" else 0.0,
                    model.geom_pos[g][2]))
    return sorted(out, key=lambda s: s[3])


@pytest.mark.parametrize("level", ["capsule", "spheres"])
def test_every_format_collides_by_the_primitives_mujoco_does(default_build, level, sdf_checker, tmp_path):
    """sim.collision = capsule or spheres reaches URDF, SDF and USD too (they shipped the hulls
    whatever it said): each format's colliders of every roller, read back by its own parser,
    are the shapes MuJoCo compiles from the MJCF, to 1 nm; libsdformat loads the SDF and
    check_urdf the URDF; USD keeps the hull drawn with its collision off."""
    pytest.importorskip("pxr")
    from dataclasses import replace

    from pxr import Usd, UsdGeom, UsdPhysics

    from omniwheel.sim.files import simulator
    from omniwheel.sim.mjcf import base_mjcf, scene_mjcf
    from omniwheel.sim.sdf import base_sdf
    from omniwheel.sim.urdf import base_urdf
    from omniwheel.sim.usd import base_stage

    sim_ = simulator(default_build, drive="speed")
    d = replace(sim_.description, roller_geoms=level)
    model = mujoco.MjModel.from_xml_string(scene_mjcf(d), assets={**sim_.meshes, "base.xml": base_mjcf(d).encode()})
    urdf = ET.fromstring(base_urdf(d))
    sdf = ET.fromstring(base_sdf(d))
    stage = base_stage(d)
    rollers = [f"wheel_1_{r.name}" for r in d.rollers]
    for name in rollers:
        want = _mujoco_shapes(model, name)
        assert want and all(s[0] != "hull" for s in want)
        got_urdf = []
        for c in urdf.find(f"link[@name='{name}']").findall("collision"):
            geom = c.find("geometry")[0]
            z = float(c.find("origin").get("xyz").split()[2]) if c.find("origin") is not None else 0.0
            got_urdf.append((geom.tag, float(geom.get("radius")), float(geom.get("length", 0)) / 2, z))
        if level == "capsule":  # URDF's capsule: its cylinder and a sphere at each end
            (cyl,) = [g for g in got_urdf if g[0] == "cylinder"]
            ends = sorted(g[3] for g in got_urdf if g[0] == "sphere")
            got_urdf = [("capsule", cyl[1], cyl[2], cyl[3])]
            np.testing.assert_allclose(ends, [-cyl[2], cyl[2]], atol=1e-9)
        got_sdf = []
        for c in sdf.find(f"model/link[@name='{name}']").findall("collision"):
            geom = c.find("geometry")[0]
            z = float(c.findtext("pose").split()[2]) if c.find("pose") is not None else 0.0
            got_sdf.append((geom.tag, float(geom.findtext("radius")), float(geom.findtext("length") or 0) / 2, z))
        got_usd = []
        for p in Usd.PrimRange(stage.GetPrimAtPath(f"/{d.name}/{name}")):
            if not p.HasAPI(UsdPhysics.CollisionAPI):
                continue
            enabled = UsdPhysics.CollisionAPI(p).GetCollisionEnabledAttr().Get()
            if p.GetName() == "hull":
                assert enabled is False  # drawn, not colliding
                continue
            if p.IsA(UsdGeom.Capsule):
                c = UsdGeom.Capsule(p)
                got_usd.append(("capsule", c.GetRadiusAttr().Get(), c.GetHeightAttr().Get() / 2, 0.0))
            else:
                sph = UsdGeom.Sphere(p)
                z = UsdGeom.Xformable(p).GetLocalTransformation()[3][2]
                got_usd.append(("sphere", sph.GetRadiusAttr().Get(), 0.0, z))
        for got in (got_urdf, got_sdf, got_usd):
            got = sorted(got, key=lambda s: s[3])
            assert [g[0] for g in got] == [w[0] for w in want], (name, got, want)
            np.testing.assert_allclose([g[1:] for g in got], [w[1:] for w in want], atol=1e-9)
    (tmp_path / "base.sdf").write_text(base_sdf(d))
    run = subprocess.run([str(sdf_checker), str(tmp_path / "base.sdf")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    (tmp_path / "base.urdf").write_text(base_urdf(d))
    assert "Successfully Parsed XML" in _check_urdf(tmp_path / "base.urdf")

"""Mesh collision geometry of real arms (docs/body-model.md): every collision geometry of
every link of the chain of the Panda (STL meshes and primitives), UR5, xArm7 and PA10, as
Pinocchio + coal load it (their own URDF, package:// and mesh readers), lies inside
surfctl's body spheres of that link; the body model is complete and reports its overshoot;
bad mesh input is a named error, the same words from C++ and Python."""
import copy
import math
from pathlib import Path

import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.errors import ScenarioError
from surfctl.scenario.loading import scenario_from_dict

from mesh_robots import ROBOTS, ROBOTS_DIR, Oracle, body_geometry, chain_geometry, pin_configuration

# Measured with body_sphere_spacing = 1 (docs/body-model.md has the table): each robot's sphere
# count (exact) and a regression bound 10 % above its worst overshoot, m.
EXPECTED = {"panda": (52, 0.046), "panda_collision": (53, 0.075), "ur5": (25, 0.077), "xarm7": (22, 0.108),
            "pa10": (69, 0.116)}


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_every_collision_point_is_inside_the_spheres(name):
    robot = ROBOTS[name]
    model = _core.RobotModel.from_urdf(robot.urdf, robot.base_link, robot.tool_link)
    body = _core.body_model(model, 1.0, urdf_path=robot.urdf)
    assert body.complete, body.missing_description(robot.urdf)
    checked = inside_spheres(name, robot.urdf, model, body)
    assert checked >= 7
    moving = [l for l in body.links if l.moving and l.spheres > 0]
    worst = max(l.overshoot for l in moving)
    count, bound = EXPECTED[name]
    print(f"{name}: {len(body.spheres)} spheres on {checked} geometries, worst overshoot {worst * 1000:.1f} mm")
    assert len(body.spheres) == count
    assert 0.0 < worst <= bound


def inside_spheres(name, urdf, model, body) -> int:
    """Every sample of every collision geometry in surfctl's body model (the chain's and the
    carried links', at the model's passive joint positions), as coal places it, is inside the
    spheres of its carrier link; returns the number of geometries checked."""
    oracle = Oracle(urdf)
    oracle.place(pin_configuration(oracle, model, np.zeros(model.dof)))
    names = list(model.link_names)
    checked = 0
    for k, link, carrier in body_geometry(oracle, model):
        spheres = [s for s in body.spheres if s.link == names.index(carrier)]
        assert spheres, f"{name}: link {link} has collision geometry and no spheres"
        c = np.array([s.center for s in spheres])
        r = np.array([s.radius for s in spheres])
        pts = oracle.points_in_link(k, frame=carrier)
        outside = (np.linalg.norm(pts[:, None, :] - c[None, :, :], axis=2) - r[None, :]).min(axis=1)
        assert outside.max() <= 1e-6, f"{name}: {oracle.geom.geometryObjects[k].name} is {outside.max():.2e} m outside"
        checked += 1
    return checked


def test_the_panda_hand_and_fingers_off_the_chain_are_covered_where_they_are_held():
    """The Panda with panda_link7 as tool link: the hand (fixed joints) and the fingers (passive
    prismatic joints, one a mimic) are off the chain; open fingers are covered where coal puts
    them, closed ones (the default) too, and a finger position outside its limits is refused."""
    robot = ROBOTS["panda"]
    model = _core.RobotModel.from_urdf(robot.urdf, robot.base_link, "panda_link7")
    carried = {a.name: model.link_names[a.chain_link] for a in model.attached_links}
    assert carried["panda_hand"] == carried["panda_leftfinger"] == carried["panda_rightfinger"] == "panda_link7"
    fingers = {j.name: j for j in model.passive_joints}
    assert fingers["panda_finger_joint2"].mimics == "panda_finger_joint1"
    closed = _core.body_model(model, 1.0, urdf_path=robot.urdf)
    assert closed.complete, closed.missing_description(robot.urdf)
    assert inside_spheres("panda", robot.urdf, model, closed) >= 10
    model.set_passive_joint_positions([("panda_finger_joint1", 0.04)])
    assert {j.name: j.position for j in model.passive_joints}["panda_finger_joint2"] == pytest.approx(0.04)
    opened = _core.body_model(model, 1.0, urdf_path=robot.urdf)
    assert inside_spheres("panda", robot.urdf, model, opened) >= 10
    left = next(l for l in opened.links if l.link == "panda_leftfinger")
    assert left.attached_to == "panda_link7" and left.spheres > 0 and left.source == "collision"
    assert dict(left.passive_joints) == {"panda_finger_joint1": 0.04}
    # The closed fingers' spheres do not hold the open fingers: the placement matters.
    model.set_passive_joint_positions([])
    with pytest.raises(AssertionError, match="outside"):
        inside_spheres("panda", robot.urdf, model, opened)
    with pytest.raises(ValueError, match=r"joint 'panda_finger_joint1' = 0.05, expected a finite value in \[0.0, 0.04\]"):
        model.set_passive_joint_positions([("panda_finger_joint1", 0.05)])


def test_model_command_lists_the_passive_joints_and_the_carried_links(capsys):
    from surfctl.cli.main import main
    robot = ROBOTS["panda"]
    assert main(["model", robot.urdf, robot.base_link, "panda_link7"]) == 0
    out = capsys.readouterr().out
    assert "passive joint panda_finger_joint1 (off the chain, prismatic, [0.000, 0.040]): held at 0 " \
           "(robot.passive_joint_positions)" in out
    assert "passive joint panda_finger_joint2 (off the chain, prismatic, [0.000, 0.040]): follows " \
           "panda_finger_joint1 at 0" in out
    assert "    panda_leftfinger: 12 spheres (collision, overshoot 8.2 mm); off the chain, carried by panda_link7 " \
           "with panda_finger_joint1 = 0" in out


def oracle_neutral(oracle):
    import pinocchio as pin
    return pin.neutral(oracle.model)


def test_a_dae_mesh_with_its_scale_and_origin(tmp_path):
    """The Panda with its visual DAE meshes as collision geometry, scaled 1.5 and shifted:
    every DAE vertex (coal's reading) inside the spheres; a scale in the cache key."""
    text = Path(ROBOTS["panda"].urdf).read_text()
    dae = text.replace("meshes/collision/", "meshes/visual/").replace(".stl", ".dae")
    dae = dae.replace('<mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link3.dae"',
                      '<mesh scale="1.5 1.5 1.5" filename="package://example-robot-data/robots/panda_description/'
                      'meshes/visual/link3.dae"')
    # In the package's folder, so that package:// resolves through the folders above the URDF.
    urdf = ROBOTS_DIR / "panda_description" / "urdf" / f"panda_dae_test_{tmp_path.name}.urdf"
    urdf.write_text(dae)
    try:
        model = _core.RobotModel.from_urdf(str(urdf), "panda_link0", "panda_hand")
        body = _core.body_model(model, 1.0, urdf_path=str(urdf))
        assert body.complete, body.missing_description(str(urdf))
        oracle = Oracle(str(urdf))
        oracle.place(oracle_neutral(oracle))
        names = list(model.link_names)
        for k, link in chain_geometry(oracle, model):
            spheres = [s for s in body.spheres if s.link == names.index(link)]
            c = np.array([s.center for s in spheres])
            r = np.array([s.radius for s in spheres])
            pts = oracle.points_in_link(k, samples=1)
            outside = (np.linalg.norm(pts[:, None, :] - c[None, :, :], axis=2) - r[None, :]).min(axis=1)
            assert outside.max() <= 1e-6, f"{link}: {outside.max():.2e} m outside"
    finally:
        urdf.unlink()


def _mesh_urdf(tmp_path, mesh_attrs: str) -> str:
    """The PA10 with link4's first collision primitive replaced by a mesh element."""
    text = surfctl.data_path("pa10.urdf").read_text()
    at = text.index('<collision name="link4_elbow">')
    g = text.index("<geometry>", at)
    e = text.index("</geometry>", g) + len("</geometry>")
    path = tmp_path / "robot" / "urdf" / "pa10_mesh.urdf"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text[:g] + f"<geometry><mesh {mesh_attrs}/></geometry>" + text[e:])
    return str(path)


def _box_stl(path: Path) -> None:
    h = 0.05
    corners = [(x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    lines = ["solid b"]
    for f in faces:
        for tri in ((f[0], f[1], f[2]), (f[0], f[2], f[3])):
            lines += ["facet normal 0 0 0", "outer loop"] + [f"vertex {corners[i][0]} {corners[i][1]} "
                                                            f"{corners[i][2]}" for i in tri] + ["endloop", "endfacet"]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines + ["endsolid b"]) + "\n")


def _scenario(paper_dict, urdf, **robot):
    data = copy.deepcopy(paper_dict)
    data["robot"].update(urdf=urdf, **robot)
    return scenario_from_dict(data, source="test.toml")


def _scenario_error(paper_dict, urdf, **robot) -> str:
    with pytest.raises(ScenarioError) as info:
        _scenario(paper_dict, urdf, **robot)
    return str(info.value)


BAD_MESHES = {
    "missing": ('filename="../meshes/none.stl"', "does not exist"),
    "unreadable": ('filename="../meshes/garbage.stl"', "cannot be read: "),
    "unknown_package": ('filename="package://no_such_pkg/a.stl"', "unknown package 'no_such_pkg' in "
                        "'package://no_such_pkg/a.stl' (searched robot.package_paths, ROS_PACKAGE_PATH and the "
                        "folders above the URDF)"),
    "zero_scale": ('filename="../meshes/box.stl" scale="1 0 1"', "scale = (1.0, 0.0, 1.0), expected finite values > 0"),
    "negative_scale": ('filename="../meshes/box.stl" scale="-1 1 1"', "scale = (-1.0, 1.0, 1.0), expected finite values > 0"),
    "no_triangles": ('filename="../meshes/lines.obj"', "has no triangles"),
}


@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_bad_mesh_input_is_a_named_error(case, paper_dict, tmp_path):
    attrs, words = BAD_MESHES[case]
    _box_stl(tmp_path / "robot" / "meshes" / "box.stl")
    (tmp_path / "robot" / "meshes" / "garbage.stl").write_bytes(b"not a mesh \x01\x02\x03")
    (tmp_path / "robot" / "meshes" / "lines.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\nl 2 3\n")
    urdf = _mesh_urdf(tmp_path, attrs)
    message = _scenario_error(paper_dict, urdf)
    assert message.startswith(f"test.toml: robot: the body model has holes: link 'link4' ({urdf}): only part of its "
                              "collision geometry can be used; cannot use mesh '"), message
    assert words in message, message


def test_package_paths_key_finds_a_package(paper_dict, tmp_path):
    _box_stl(tmp_path / "pkgs" / "my_meshes" / "box.stl")
    urdf = _mesh_urdf(tmp_path, 'filename="package://my_meshes/box.stl"')
    assert "unknown package 'my_meshes'" in _scenario_error(paper_dict, urdf)
    s = _scenario(paper_dict, urdf, package_paths=[str(tmp_path / "pkgs")])
    body = surfctl.scenario.build.build_body_model(s, surfctl.scenario.build.build_model(s))
    link4 = [l for l in body.links if l.link == "link4"][0]
    assert body.complete and link4.source == "collision" and link4.spheres > 0
    with pytest.raises(ScenarioError) as info:
        _scenario(paper_dict, urdf, package_paths="pkgs")
    assert str(info.value) == "test.toml: robot.package_paths: got 'pkgs' (a string), expected an array of folder paths"
    with pytest.raises(ScenarioError) as info:
        _scenario(paper_dict, urdf, package_paths=["a", 3])
    assert info.value.field == "robot.package_paths[1]"


def test_mesh_covering_binding_reports_the_covering():
    path = str(ROBOTS_DIR / "ur_description/meshes/ur5/collision/upperarm.stl")
    a = _core.mesh_covering(path)
    assert a.closed and a.triangles > 100 and len(a.radii) == a.centers.shape[0] >= 3
    assert 0 < a.overshoot < 0.1
    b = _core.mesh_covering(path, (2.0, 2.0, 2.0))
    assert math.isclose(max(b.radii), 2 * max(a.radii), rel_tol=1e-6)

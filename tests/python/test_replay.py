"""The 3-D replay (surfctl/replay/page.py, docs/replay.md): its frame data against the log and the C++
model, a self-contained page with no network resource, and — in headless Chromium with software
GL — a page that draws (screenshots at two times differ and are not blank) and logs no error."""
import base64
import io
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import surfctl
from surfctl.replay import page as replay
from surfctl.replay import scene as replay_scene
from surfctl.cli.main import main
from surfctl.native.enums import TaskPhase
from surfctl.replay.scene import read_mesh_file, resolve_mesh_path, surface_mesh

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="LOUD SKIP: chromium is not installed, so the replay's browser tests did NOT run "
    "(scripts/install-system-deps.sh installs it; CI runs them)")
#: http(s) strings that are identifiers, not resources: XML namespaces inside three.js.
NAMESPACES = {"http://www.w3.org/1999/xhtml", "http://www.w3.org/2000/svg"}


@pytest.fixture(scope="module")
def paper_run():
    """The whole paper run (about a second of wall time): approach, contact, Stabilize, Track."""
    sim = surfctl.Simulation(surfctl.load_scenario("paper"))
    sim.run()
    return sim, sim.log


@pytest.fixture(scope="module")
def page(paper_run, tmp_path_factory):
    sim, log = paper_run
    path = tmp_path_factory.mktemp("replay") / "replay.html"
    replay.write_replay(path, log, sim.model, sim.scene, sim.belt)
    return path


def test_the_paper_replay_is_small(paper_run, page):
    sim, log = paper_run
    assert sim.finished and (log.phase == TaskPhase.TRACK).any()  # the whole run, Track included
    size = page.stat().st_size
    assert size <= 10e6  # the bound
    assert size <= 2.5e6, f"{size / 1e6:.2f} MB: the page grew (measured 1.66 MB)"


def _pose(entry, i):
    """The 4x4 pose of link i from a frame's (x, y, z, qx, qy, qz, qw) block."""
    x, y, z, qx, qy, qz, qw = entry[7 * i: 7 * i + 7]
    R = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                  [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                  [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, (x, y, z)
    return T


def test_the_frames_agree_with_the_log(paper_run, page):
    sim, log = paper_run
    data = replay.read_replay_data(page.read_text(encoding="utf-8"))
    frames = data["frames"]
    rows = np.array(frames["row"])
    assert rows[0] == 0 and rows[-1] == len(log) - 1
    assert np.median(np.diff(frames["time"])) == pytest.approx(1 / replay.DEFAULT_RATE_HZ, abs=1e-9)  # 50 Hz
    tool_link = sim.model.link_names.index(sim.model.tool_link)
    for k in (0, len(rows) // 3, len(rows) // 2, len(rows) - 1):
        r = rows[k]
        np.testing.assert_allclose(frames["q"][k], log.q[r], atol=1e-7)
        assert frames["time"][k] == pytest.approx(log.time[r], abs=1e-6)
        assert frames["phase"][k] == log.phase[r] and frames["mode"][k] == log.mode[r]
        # The page's link poses are the C++ model's, and they put the tool where the plant logged it.
        for i, name in enumerate(sim.model.link_names):
            np.testing.assert_allclose(_pose(frames["links"][k], i), sim.model.link_pose(log.q[r], name), atol=2e-5)
        tip = _pose(frames["links"][k], tool_link) @ np.append(sim.model.tool_offset, 1.0)
        np.testing.assert_allclose(tip[:3], log.tool[r], atol=3e-5)
        np.testing.assert_allclose(frames["force"][k], log.force[r], atol=1e-4)


def test_the_scene_is_the_runs(paper_run, page):
    sim, _ = paper_run
    scene = replay.read_replay_data(page.read_text(encoding="utf-8"))["scene"]
    assert len(scene["obstacles"]) == len(sim.scene.obstacles) == 2
    assert [link["name"] for link in scene["links"]] == list(sim.model.link_names)
    shapes = sum(len(link["shapes"]) for link in scene["links"])
    assert shapes == sum(len(sim.model.collision_shapes(n)) for n in sim.model.link_names) > 10
    assert sum(len(link["spheres"]) for link in scene["links"]) == len(sim.scene.body_spheres)
    surface = scene["surface"]
    points = np.array(surface["positions"]).reshape(-1, 3)
    # Every vertex is on the ellipsoid, and the region mask is the regions' balls.
    signed = [sim.surface.project(p).signed_distance for p in points[::97]]
    assert np.max(np.abs(signed)) < 1e-4
    mask = np.array(surface["region_mask"], dtype=bool)
    inside = np.zeros(len(points), dtype=bool)
    for r in sim.scene.regions:
        inside |= np.linalg.norm(points - r.center, axis=1) < r.radius
    assert mask.any() and np.array_equal(mask, inside)
    outer = np.array(surface["belt_outer"]).reshape(-1, 3)
    offset = [sim.surface.project(p).signed_distance for p in outer[::97]]
    np.testing.assert_allclose(offset, sim.belt.delta - sim.belt.eps_d, atol=1e-4)  # g2 = g + (delta - eps_d) N


@pytest.mark.parametrize("kind", ["sphere", "plane", "cylinder", "bspline"])
def test_every_surface_type_meshes(kind):
    surfaces = {"sphere": surfctl.Sphere(np.zeros(3), 0.4),
                "plane": surfctl.Plane(np.eye(4), 0.5, 0.3),
                "cylinder": surfctl.Cylinder(np.eye(4), 0.3, 0.4),
                "bspline": surfctl.BSplineSurface(surfctl.load_scenario("panel").surface.control_points)}
    s = surfaces[kind]
    mesh = surface_mesh(s, n1=9, n2=5)
    points = np.array(mesh["positions"]).reshape(-1, 3)
    assert len(points) == 45 and max(mesh["indices"]) == 44 and len(mesh["indices"]) == 8 * 4 * 6
    assert max(abs(s.project(p).signed_distance) for p in points) < 1e-5  # positions are rounded to 10 µm


def test_mesh_files_are_read(tmp_path):
    """The replay reads meshes through the core's assimp reader (STL, OBJ, DAE alike) and finds
    them as the body model does."""
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype="<f4")
    binary = bytearray(80) + np.uint32(1).tobytes() + np.zeros(3, "<f4").tobytes() + tri.tobytes() + bytes(2)
    (tmp_path / "a.stl").write_bytes(bytes(binary))
    (tmp_path / "b.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    v, f = read_mesh_file(tmp_path / "a.stl")
    np.testing.assert_allclose(v[f].reshape(-1, 3), tri, atol=1e-7)
    v, f = read_mesh_file(tmp_path / "b.obj", (2.0, 1.0, 1.0))
    assert len(f) == 2 and np.ptp(v[:, 0]) == pytest.approx(2.0)
    (tmp_path / "c.dae").write_text("not a mesh")
    with pytest.raises(ValueError):
        read_mesh_file(tmp_path / "c.dae")
    pkg = tmp_path / "robot_description"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "meshes" / "l.stl").write_bytes(bytes(binary))
    (pkg / "urdf").mkdir()
    urdf = str(pkg / "urdf" / "r.urdf")
    Path(urdf).write_text("<robot name='r'/>")
    assert resolve_mesh_path("package://robot_description/meshes/l.stl", urdf).resolve() == pkg / "meshes" / "l.stl"
    assert resolve_mesh_path("../meshes/l.stl", urdf).resolve() == pkg / "meshes" / "l.stl"
    assert resolve_mesh_path("package://no_such_package_here/l.stl", urdf) is None


def test_a_dae_mesh_of_a_real_robot_is_drawn():
    """Every mesh of the example-robot-data Panda (DAE visual meshes exist beside the STL
    collision ones) is readable by the replay's reader."""
    robots = pytest.importorskip("mesh_robots")
    meshes = sorted((Path(robots.ROBOTS_DIR) / "panda_description" / "meshes").rglob("*.dae"))
    assert meshes, "example-robot-data (the test extra) must ship the Panda's DAE meshes"
    v, f = read_mesh_file(meshes[0])
    assert len(v) > 0 and len(f) > 0 and f.max() < len(v)


SCALED_MESH_URDF = """<robot name="scaled">
  <link name="base"/>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="a.stl" scale="2 3 0.5"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>"""


def test_a_mesh_is_drawn_with_its_urdf_scale(tmp_path):
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 1]], dtype="<f4")
    binary = bytearray(80) + np.uint32(1).tobytes() + np.zeros(3, "<f4").tobytes() + tri.tobytes() + bytes(2)
    (tmp_path / "a.stl").write_bytes(bytes(binary))
    urdf = tmp_path / "r.urdf"
    urdf.write_text(SCALED_MESH_URDF)
    model = surfctl._core.RobotModel.from_urdf(str(urdf), "base", "arm")
    notes = []
    (shape,) = replay_scene._link_geometry(model, 1, str(urdf), (), notes)
    assert notes == []
    np.testing.assert_allclose(np.reshape(shape["positions"], (-1, 3)), tri * np.array([2.0, 3.0, 0.5]), atol=1e-6)


def _placed(entry) -> np.ndarray:
    T = np.reshape(entry["pose"], (4, 4)).T  # column-major in the page data
    return np.reshape(entry["positions"], (-1, 3)) @ T[:3, :3].T + T[:3, 3]


def _within(a: np.ndarray, b: np.ndarray, tol: float, samples: int = 300) -> bool:
    """Every one of `samples` points of a (evenly picked) lies within tol of a point of b."""
    picked = a[np.linspace(0, len(a) - 1, min(samples, len(a))).astype(int)]
    return bool((np.linalg.norm(picked[:, None, :] - b[None, :, :], axis=2).min(axis=1) <= tol).all())


def test_links_off_the_chain_are_drawn_in_their_carriers_frame():
    """The Panda with tool link panda_link7: the hand's and the fingers' meshes are drawn with
    panda_link7 (fingers opened to 3 cm), each where Pinocchio + coal place that geometry in
    panda_link7's frame (their own URDF and mesh loaders)."""
    robots = pytest.importorskip("mesh_robots")
    robot = robots.ROBOTS["panda"]
    model = surfctl._core.RobotModel.from_urdf(robot.urdf, robot.base_link, "panda_link7")
    model.set_passive_joint_positions([("panda_finger_joint1", 0.03)])
    index = list(model.link_names).index("panda_link7")
    notes = []
    drawn = replay_scene._link_geometry(model, index, robot.urdf, (), notes)
    assert notes == []
    oracle = robots.Oracle(robot.urdf)
    oracle.place(robots.pin_configuration(oracle, model, np.zeros(model.dof)))
    expected = [(k, link) for k, link, carrier in robots.body_geometry(oracle, model) if carrier == "panda_link7"]
    assert {link for _, link in expected} >= {"panda_link7", "panda_hand", "panda_leftfinger", "panda_rightfinger"}
    assert len(drawn) == len(expected)
    poses = [np.reshape(e["pose"], (4, 4)).T for e in drawn]  # column-major in the page data
    for k, link in expected:
        # Where coal places the geometry, in panda_link7's frame.
        shape = oracle.geom.geometryObjects[k].geometry
        lMg = oracle.data.oMf[oracle.model.getFrameId("panda_link7")].inverse() * oracle.gdata.oMg[k]
        if hasattr(shape, "tri_indices"):
            truth = np.array(shape.vertices()) @ lMg.rotation.T + lMg.translation
            placed = [_placed(e) for e in drawn if e["type"] == "mesh"]
            assert any(_within(truth, p, 2e-5) and _within(p, truth, 2e-5) for p in placed), link
        else:
            assert any(np.allclose(T, lMg.homogeneous, atol=2e-6) for T in poses), link
    # Closed, the fingers' shapes (and only theirs) are drawn elsewhere.
    model.set_passive_joint_positions([])
    closed = [np.reshape(e["pose"], (4, 4)).T for e in replay_scene._link_geometry(model, index, robot.urdf, (), [])]
    moved = sum(not np.allclose(a, b, atol=1e-6) for a, b in zip(poses, closed))
    assert moved == sum(link.endswith("finger") for _, link in expected) >= 2


def test_meshes_are_found_through_the_scenarios_package_paths(tmp_path):
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 1]], dtype="<f4")
    binary = bytearray(80) + np.uint32(1).tobytes() + np.zeros(3, "<f4").tobytes() + tri.tobytes() + bytes(2)
    (tmp_path / "elsewhere" / "my_arm" / "meshes").mkdir(parents=True)
    (tmp_path / "elsewhere" / "my_arm" / "meshes" / "a.stl").write_bytes(bytes(binary))
    (tmp_path / "urdf").mkdir()
    urdf = tmp_path / "urdf" / "r.urdf"
    urdf.write_text(SCALED_MESH_URDF.replace('filename="a.stl"', 'filename="package://my_arm/meshes/a.stl"'))
    model = surfctl._core.RobotModel.from_urdf(str(urdf), "base", "arm")
    notes = []
    assert replay_scene._link_geometry(model, 1, str(urdf), (), notes) == []
    assert len(notes) == 1 and "package://my_arm/meshes/a.stl" in notes[0], notes
    notes = []
    (shape,) = replay_scene._link_geometry(model, 1, str(urdf), [str(tmp_path / "elsewhere")], notes)
    assert notes == [] and shape["type"] == "mesh"


def resource_urls(html: str):
    """Every http(s) URL in the page that is not an XML namespace identifier."""
    return sorted(set(re.findall(r"https?://[^\s\"'<>)\\]+", html)) - NAMESPACES)


def test_the_page_is_self_contained(page):
    html = page.read_text(encoding="utf-8")
    assert resource_urls(html) == []
    assert not re.search(r"<(script|link|img|iframe)[^>]*\s(src|href)\s*=", html, re.I)
    assert "THREE.OrbitControls" in html and 'id="surfctl-replay-data"' in html
    # The check finds a resource that is there.
    assert resource_urls(html.replace("</head>", '<script src="https://cdn.example/three.js"></script></head>')) \
        == ["https://cdn.example/three.js"]


def test_a_saved_log_replays_with_the_scenario_it_carries(paper_run, page, tmp_path):
    sim, log = paper_run
    log.to_npz(tmp_path / "log.npz")
    out = tmp_path / "again.html"
    assert main(["replay", str(tmp_path / "log.npz"), "--out", str(out)]) == 0
    again = replay.read_replay_data(out.read_text(encoding="utf-8"))
    first = replay.read_replay_data(page.read_text(encoding="utf-8"))
    assert again["frames"] == first["frames"] and again["scene"] == first["scene"]
    # A log without its scenario says so.
    bare = surfctl.Log(dict(log.arrays), {k: v for k, v in log.meta.items() if k != "scenario_spec"})
    (tmp_path / "bare").mkdir()
    bare.to_npz(tmp_path / "bare" / "log.npz")
    assert main(["replay", str(tmp_path / "bare" / "log.npz")]) == 2


def test_the_scenario_round_trips_through_json():
    s = surfctl.load_scenario("paper")
    assert surfctl.Scenario.from_dict(json.loads(json.dumps(s.to_dict()))) == s
    panel = surfctl.load_scenario("panel")  # a B-spline's control grid: nested tuples
    assert surfctl.Scenario.from_dict(json.loads(json.dumps(panel.to_dict()))) == panel
    with pytest.raises(surfctl.ScenarioError, match="scenario.robot.colour"):
        surfctl.Scenario.from_dict(dict(s.to_dict(), robot=dict(s.to_dict()["robot"], colour=1)))


# ---------------------------------------------------------------------- in a browser
def _chromium(url: str, *extra: str, timeout: float = 90):
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
           "--enable-unsafe-swiftshader", "--hide-scrollbars", "--virtual-time-budget=3000",
           "--host-resolver-rules=MAP * ~NOTFOUND", *extra, url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


#: Put before every other script of a page: records errors, failed loads and console errors in the DOM.
ERROR_SINK = """<script>
(function () {
  var errors = [];
  function note(text) { errors.push(String(text)); document.documentElement.setAttribute("data-errors", JSON.stringify(errors)); }
  window.addEventListener("error", function (e) { note(e.message || ("failed to load " + (e.target && (e.target.src || e.target.href)))); }, true);
  window.addEventListener("unhandledrejection", function (e) { note("unhandled rejection: " + e.reason); });
  var error = console.error, warn = console.warn;
  console.error = function () { note("console.error: " + Array.prototype.join.call(arguments, " ")); error.apply(console, arguments); };
  console.warn = function () { note("console.warn: " + Array.prototype.join.call(arguments, " ")); warn.apply(console, arguments); };
  document.documentElement.setAttribute("data-errors", "[]");
})();
</script>"""


#: Put after the page's scripts: grabs the canvas as the page opened (#t=...), then seeks with a new
#: #t (the page's hashchange path) and grabs it again; both with the frame shown and the play button.
SHOTS = """<script>
(function () {
  var canvas = document.querySelector("#view canvas"), shots = {};
  function grab(name) {
    shots[name] = {png: canvas.toDataURL("image/png"), frame: document.body.dataset.frame,
                   button: document.getElementById("play").textContent};
  }
  grab("first");
  window.addEventListener("hashchange", function () {
    grab("later");
    document.documentElement.setAttribute("data-shots", JSON.stringify(shots));
  });
  window.location.hash = "#t=@LATER@";
})();
</script>"""


def _unescape(text: str) -> str:
    return text.replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")


def _page_report(html: str, tmp: Path, fragment: str = "", later=None):
    """(errors, shots) of a page run in Chromium: the error sink put in first and, with `later`, the
    canvas grabbed as opened and after seeking to t = later."""
    probe = tmp / "probe.html"
    html = html.replace("<head>", "<head>" + ERROR_SINK, 1)
    if later is not None:
        html = html.replace("</body>", SHOTS.replace("@LATER@", str(later)) + "</body>", 1)
    probe.write_text(html, encoding="utf-8")
    dom = _chromium(probe.as_uri() + fragment, "--dump-dom", "--window-size=800,600").stdout
    m = re.search(r'<html[^>]*data-errors="([^"]*)"', dom)
    assert m, "the error sink did not run: " + dom[:500]
    shots = re.search(r'<html[^>]*data-shots="([^"]*)"', dom)
    return json.loads(_unescape(m.group(1))), json.loads(_unescape(shots.group(1))) if shots else None


def _image(shot) -> np.ndarray:
    import matplotlib.image

    header, encoded = shot["png"].split(",", 1)
    assert header == "data:image/png;base64"
    return matplotlib.image.imread(io.BytesIO(base64.b64decode(encoded)), format="png")[..., :3]


@needs_chromium
def test_the_error_sink_catches_an_error(tmp_path):
    errors, _ = _page_report("<html><head></head><body><script>undefinedFunction();</script>"
                             '<script src="https://cdn.example/x.js"></script></body></html>', tmp_path)
    assert any("undefinedFunction" in e for e in errors) and any("x.js" in e for e in errors), errors


@needs_chromium
def test_the_page_draws_in_a_browser_without_errors(page, tmp_path):
    """One browser run: no error; #t=0 opens paused at frame 0; #t=12 shows t = 12 s; both views drawn."""
    times = np.array(replay.read_replay_data(page.read_text(encoding="utf-8"))["frames"]["time"])
    errors, shots = _page_report(page.read_text(encoding="utf-8"), tmp_path, "#t=0", later=12)
    assert errors == []
    assert shots is not None, "the page did not reach the probe (no hashchange handled)"
    first, later = shots["first"], shots["later"]
    assert (first["frame"], first["button"]) == ("0", "play")  # opened paused at t = 0
    assert (later["frame"], later["button"]) == (str(int(np.flatnonzero(times <= 12.0)[-1])), "play")
    images = [_image(first), _image(later)]
    for image in images:
        assert image.shape[1] == 800 and image.shape[0] > 400  # the window less the browser's own bar
        assert image.std() > 0.05  # not one colour
        colours = np.unique((image.reshape(-1, 3) * 255).astype(np.uint8), axis=0)
        assert len(colours) > 200  # shaded geometry, not a blank canvas
    moved = np.abs(images[0] - images[1]).max(axis=-1) > 0.1
    assert moved.mean() > 0.005, f"only {moved.mean():.4f} of the canvas changed between t = 0 and t = 12 s"


def test_surfctl_run_writes_the_replay_beside_the_figures(tmp_path, capsys):
    assert main(["run", "paper", "--max-duration", "1", "--out", str(tmp_path), "--no-plots", "--no-fail",
                 "--no-progress"]) == 0
    data = replay.read_replay_data((tmp_path / "replay.html").read_text(encoding="utf-8"))
    assert data["frames"]["time"][-1] == pytest.approx(1.0, abs=0.01) and data["scenario"] == "paper"
    assert "replay: " in capsys.readouterr().out
    assert main(["run", "paper", "--max-duration", "0.1", "--out", str(tmp_path / "none"), "--no-plots",
                 "--no-fail", "--no-progress", "--no-replay"]) == 0
    assert not (tmp_path / "none" / "replay.html").exists()

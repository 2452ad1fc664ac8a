"""The acceptance matrix's scenarios (tests/python/test_surface_matrix.py, bench/surface_matrix.py):
every surface type in two poses × {stabilize only, ellipse path, raster path}, built from
paper.toml with overrides — the PA10, the ODE plant, the dynamic controller, F_d and K_e of
the paper — so that only the surface, the target and the path differ from the paper's run.

Poses are the ones a user would pick in front of the PA10 (base at (0, -0.8, -0.5)): the
paper's ellipsoid and a smaller turned one; two spheres; a wall facing the robot and a
tilted, turned wall (plane patches: the paper's start lies beyond the wall's edge, so the
approach carries the tool over it — the PLANE-WALL case of issue 14); an upright column
and a horizontal pipe (cylinder walls). Paths are in the surface's own (s1, s2): radians
of longitude/latitude on the closed surfaces, metres on a patch, (rad, m) on a cylinder.
Two first choices were refused at set-up by the path lifting: a raster from the paper's
target (it runs towards +s1, +s2, where the arm nears a singularity: task-Jacobian singular
value 0.004 at u = 0.19 for 0.3 × 0.16 rad, 0.0005 at u = 0.29 for 0.2 × 0.1 rad), so the
paper ellipsoid's raster starts at a target nearer the robot; and the centred sphere's
0.25 × 0.15 rad ellipse (joint 4 within 0.0997 rad of its limit, margin 0.1 required),
made 0.2 × 0.12 rad.
"""
import copy
import math

# Short phases: the matrix must cost minutes of CI, not the paper run's 20 s each. What is left
# is the tracking phase's simulated length (measured 2026-12-15: 22-27 s on the cylinders, 57 s
# for sphere-centre's ellipse, 6-11 s elsewhere; 60-95 us of CPU a step, so 1.0-1.5 s of CPU per
# such case, the rest of their wall time being the shared machine): the path's time scaling is
# uniform in u, so the wrist's (j5) peak rate along the lifted path — 2.9x its mean on the
# column's ellipse, 5.7x on sphere-centre's — sets the pace of the whole path.
_TIMES = {"approach_timeout": 20.0, "stabilize_duration": 2.5, "track_settle": 0.5}

#: The tilted wall's target, 5 cm to world −x of the patch centre. The centre itself
#: (TILTED_CENTRE) lies where the approach passes a spurious minimum of V: it lands or is
#: trapped depending on millimetres of the trajectory (docs/navigation.md §5.1;
#: tests/python/test_approach_stall.py keeps it as the trapped case). From here the approach
#: lands at every sub-step count 1–5 (measured 2026-12-23).
TILTED_CENTRE = [0.15, -0.22, 0.05]
TILTED_TARGET = [0.10, -0.22, 0.05]

SURFACES = {
    "ellipsoid-paper": ({"type": "ellipsoid", "center": [0.0, 0.0, 0.0], "semi_axes": [0.75, 0.25, 0.35]},
                        [0.49, -0.16, 0.13], (0.25, 0.15), (0.2, 0.1), [0.3, -0.22, 0.0]),
    "ellipsoid-turned": ({"type": "ellipsoid", "center": [0.1, 0.05, 0.05], "semi_axes": [0.45, 0.22, 0.3],
                          "rotation_rpy": [0.0, 0.2, 0.35]},
                         [0.2, -0.2, 0.1], (0.25, 0.15), (0.3, 0.16)),
    "sphere-centre": ({"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.3},
                      [0.1, -0.28, 0.05], (0.2, 0.12), (0.3, 0.16)),
    "sphere-offset": ({"type": "sphere", "center": [0.25, -0.05, 0.15], "radius": 0.25},
                      [0.2, -0.28, 0.1], (0.25, 0.15), (0.3, 0.16)),
    "plane-wall": ({"type": "plane", "position": [0.0, -0.25, 0.0], "rpy": [math.pi / 2, 0.0, 0.0],
                    "half_extents": [0.35, 0.3]},
                   [0.1, -0.25, 0.05], (0.08, 0.06), (0.12, 0.08)),
    "plane-tilted": ({"type": "plane", "position": [0.15, -0.22, 0.05], "rpy": [math.pi / 2 + 0.3, 0.0, 0.4],
                      "half_extents": [0.3, 0.25]},
                     TILTED_TARGET, (0.08, 0.06), (0.12, 0.08)),
    "cylinder-column": ({"type": "cylinder", "position": [0.0, 0.05, 0.0], "rpy": [0.0, 0.0, 0.0], "radius": 0.25,
                         "half_length": 0.35},
                        [0.05, -0.2, 0.05], (0.3, 0.06), (0.4, 0.1)),
    "cylinder-pipe": ({"type": "cylinder", "position": [0.1, 0.0, 0.0], "rpy": [0.0, math.pi / 2, 0.0],
                       "radius": 0.2, "half_length": 0.4},
                      [0.15, -0.2, 0.02], (0.3, 0.06), (0.4, 0.1)),
}

TASKS = ("stabilize", "ellipse", "raster")

CASES = [(surface, task) for surface in SURFACES for task in TASKS]


def case_id(case) -> str:
    return f"{case[0]}-{case[1]}"


def scenario_dict(paper_dict, surface_name: str, task: str) -> dict:
    """paper.toml's tables with the case's surface, target and path."""
    d = copy.deepcopy(paper_dict)
    shape, target, ellipse_radii, raster_size, *raster_target = SURFACES[surface_name]
    if task == "raster" and raster_target:
        target = raster_target[0]
    d["name"] = f"matrix-{surface_name}-{task}"
    d["surface"] = {**shape, "stiffness": d["surface"]["stiffness"], "damping": d["surface"]["damping"],
                    "friction": d["surface"]["friction"]}
    d.pop("regions", None)  # the paper's regions are holes in the paper's ellipsoid only
    if not surface_name.startswith("ellipsoid-paper"):
        d.pop("obstacles", None)  # placed around the paper's ellipsoid
    d["task"].update(target=list(target), **_TIMES)
    if task == "stabilize":
        d["task"]["path"] = {"type": "none"}
    elif task == "ellipse":
        d["task"]["path"] = {"type": "ellipse", "start_at_target": True, "start_angle": 0.0,
                             "radii_s1s2": list(ellipse_radii), "alpha": 0.5}
    else:
        d["task"]["path"] = {"type": "raster", "start_at_target": True, "width_s1": raster_size[0],
                             "height_s2": raster_size[1], "passes": 3, "alpha": 0.5}
    return d

"""The static part of a replay (docs/replay.md): the surface as a triangle mesh with its regions
marked, the belt zone's outer layer, the obstacles, and each link's geometry in its own frame.

Everything here is plain lists of numbers (JSON) made from the C++ objects the run used: the
surface is sampled through ``Surface.point`` over its parameter domain, so every surface type
the core knows is meshed the same way; the arm is its URDF collision geometry
(``RobotModel.collision_shapes``), plus the body spheres of the body model, which the page
draws for links that have no drawable geometry (and for any link on request).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import _core

__all__ = ["surface_mesh", "scene_description", "read_mesh_file", "resolve_mesh_path"]

_DECIMALS = 5  # 10 µm: far below what a screen shows, and it keeps the file small


def _rounded(a: np.ndarray, decimals: int = _DECIMALS) -> List[float]:
    return np.round(np.asarray(a, dtype=float), decimals).ravel().tolist()


def _grid(surface: _core.Surface, n1: int, n2: int) -> Tuple[np.ndarray, np.ndarray]:
    """Grid parameters over the surface's domain; a periodic parameter's seam is closed by the last column."""
    b = surface.param_bounds()
    s1 = np.linspace(b.s1_min, b.s1_max, n1)
    s2 = np.linspace(b.s2_min, b.s2_max, n2)
    return s1, s2


def surface_mesh(surface: _core.Surface, regions=(), belt: Optional[_core.BeltZone] = None,
                 n1: int = 97, n2: int = 49) -> Dict[str, Any]:
    """The surface as triangles: positions (flat xyz), indices, region_mask (1 where a vertex is in a
    surface region, i.e. inside a region's ball) and, with a belt zone, belt_outer: the same grid on
    g2 = g + (delta - eps_d) N, the outer boundary of the belt zone."""
    s1, s2 = _grid(surface, n1, n2)
    points = np.array([[surface.point(a, c) for a in s1] for c in s2]).reshape(-1, 3)
    if not np.all(np.isfinite(points)):
        raise ValueError(f"the {surface.type_name()} surface has non-finite points on its parameter grid")
    mask = np.zeros(len(points), dtype=bool)
    for r in regions:
        mask |= np.linalg.norm(points - np.asarray(r.center), axis=1) < r.radius
    i = np.arange(n1 - 1)[None, :] + n1 * np.arange(n2 - 1)[:, None]
    quads = np.stack([i, i + 1, i + n1 + 1, i, i + n1 + 1, i + n1], axis=-1).reshape(-1)
    out: Dict[str, Any] = {"type": surface.type_name(), "positions": _rounded(points), "indices": quads.tolist(),
                           "region_mask": mask.astype(int).tolist()}
    if belt is not None:
        outer = np.array([[belt.g2(a, c) for a in s1] for c in s2]).reshape(-1, 3)
        out["belt_outer"] = _rounded(outer)
    return out


# ---------------------------------------------------------------------- mesh files
def resolve_mesh_path(filename: str, urdf_path: Optional[str],
                      package_paths: Sequence[str] = ()) -> Optional[Path]:
    """The file a URDF mesh reference names, found as the body model finds it (the core's
    resolve_mesh_path: package://, file://, absolute, relative to the URDF); None if not found."""
    try:
        return Path(_core.resolve_mesh_path(filename, urdf_path or "", list(package_paths)))
    except ValueError:
        return None


def read_mesh_file(path: Path, scale: Sequence[float] = (1.0, 1.0, 1.0)) -> Tuple[np.ndarray, np.ndarray]:
    """(vertices (n x 3, scale applied), triangles (m x 3)) of any mesh file assimp reads (STL,
    OBJ, DAE, ...), read by the core exactly as the sphere covering reads it."""
    vertices, triangles = _core.read_triangle_mesh(str(path), np.asarray(scale, dtype=float))
    return np.asarray(vertices, dtype=float), np.asarray(triangles, dtype=np.int64)


# ---------------------------------------------------------------------- the arm
def _column_major(T: np.ndarray) -> List[float]:
    return _rounded(np.asarray(T).T, 6)


def _shapes(link: str, label: str, shapes: Sequence[Dict[str, Any]], link_T: np.ndarray,
            urdf_path: Optional[str], package_paths: Sequence[str], notes: List[str]) -> List[Dict[str, Any]]:
    """Drawable entries for `shapes`, posed in chain link `link`'s frame by `link_T` (identity for
    the link's own shapes, chain_T_link for a carried link's); `label` names the link in notes."""
    out = []
    for shape in shapes:
        pose = link_T @ np.asarray(shape["pose"])
        entry = {"type": shape["type"], "pose": _column_major(pose), "size": _rounded(shape["size"], 6)}
        if shape["type"] == "mesh":
            path = resolve_mesh_path(shape["mesh_filename"], urdf_path, package_paths)
            if path is None:
                notes.append(f"{label}: mesh {shape['mesh_filename']!r} not found; drawn by the body spheres of {link!r}")
                continue
            try:
                vertices, faces = read_mesh_file(path, shape["size"])  # a mesh's size is the URDF's scale
            except (ValueError, OSError) as exc:
                notes.append(f"{label}: {exc}; drawn by the body spheres of {link!r}")
                continue
            entry.update(type="mesh", positions=_rounded(vertices), indices=faces.ravel().tolist())
        out.append(entry)
    return out


def _link_geometry(model: _core.RobotModel, index: int, urdf_path: Optional[str], package_paths: Sequence[str],
                   notes: List[str]) -> List[Dict[str, Any]]:
    """A chain link's collision shapes and those of the links it carries (docs/body-model.md),
    all in its frame: the page poses them with the chain link's pose."""
    link = model.link_names[index]
    shapes = _shapes(link, f"link {link!r}", model.collision_shapes(link), np.eye(4), urdf_path, package_paths, notes)
    for a in model.attached_links:
        if a.chain_link != index or a.unplaceable:  # a link with no pose is a hole of the body model
            continue
        shapes += _shapes(link, f"link {a.name!r} (carried by {link!r})", a.collision_shapes,
                          np.asarray(a.chain_T_link), urdf_path, package_paths, notes)
    return shapes


def scene_description(model: _core.RobotModel, scene: _core.Scene, belt: Optional[_core.BeltZone] = None,
                      urdf_path: Optional[str] = None, force_scale: float = 0.05,
                      package_paths: Sequence[str] = ()) -> Dict[str, Any]:
    """The static scene of a replay as JSON-ready data; ``notes`` lists what could not be drawn as given.
    Meshes are found as the body model finds them: ``package_paths`` is the scenario's robot.package_paths."""
    notes: List[str] = []
    links = []
    names = list(model.link_names)
    spheres: List[List[Dict[str, Any]]] = [[] for _ in names]
    for s in scene.body_spheres:
        spheres[s.link].append({"center": _rounded(s.center, 6), "radius": round(float(s.radius), 6)})
    for i, name in enumerate(names):
        links.append({"name": name, "shapes": _link_geometry(model, i, urdf_path, package_paths, notes),
                      "spheres": spheres[i]})
    surface = scene.surface
    obstacles = [{"center": _rounded(o.shape.center, 6), "semi_axes": _rounded(o.shape.semi_axes, 6),
                  "rotation": np.round(np.asarray(o.shape.rotation), 9).tolist()} for o in scene.obstacles]
    return {
        "surface": surface_mesh(surface, scene.regions, belt) if surface is not None else None,
        "obstacles": obstacles,
        "regions": [{"center": _rounded(r.center, 6), "radius": float(r.radius)} for r in scene.regions],
        "links": links,
        "tip_radius": float(scene.tip_radius),
        "base": _rounded(np.asarray(model.base_placement)[:3, 3], 6),
        "force_scale": float(force_scale),
        "notes": notes,
    }


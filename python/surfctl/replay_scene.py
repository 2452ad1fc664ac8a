"""The static part of a replay (docs/replay.md): the surface as a triangle mesh with its regions
marked, the belt zone's outer layer, the obstacles, and each link's geometry in its own frame.

Everything here is plain lists of numbers (JSON) made from the C++ objects the run used: the
surface is sampled through ``Surface.point`` over its parameter domain, so every surface type
the core knows is meshed the same way; the arm is its URDF collision geometry
(``RobotModel.collision_shapes``), plus the body spheres of the body model, which the page
draws for links that have no drawable geometry (and for any link on request).
"""
from __future__ import annotations

import re
import struct
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _core

__all__ = ["surface_mesh", "scene_description", "read_mesh_file", "resolve_mesh_path", "MESH_SUFFIXES"]

#: Mesh files the replay can draw (read here, without a mesh library); others fall back to body spheres.
MESH_SUFFIXES = (".stl", ".obj")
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
def resolve_mesh_path(filename: str, urdf_path: Optional[str]) -> Optional[Path]:
    """The file a URDF mesh reference names: an absolute path, file://, a path relative to the URDF,
    or package://NAME/REST found as a folder NAME beside the URDF or in one of its parent folders."""
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    base = Path(urdf_path).resolve().parent if urdf_path else None
    m = re.match(r"package://([^/]+)/(.*)", filename)
    if m:
        if base is None:
            return None
        package, rest = m.group(1), m.group(2)
        for folder in (base, *base.parents):
            candidates = [folder / package / rest] + ([folder / rest] if folder.name == package else [])
            for candidate in candidates:
                if candidate.exists():
                    return candidate
        return None
    p = Path(filename)
    if not p.is_absolute() and base is not None:
        p = base / p
    return p if p.exists() else None


def _read_stl(data: bytes) -> Tuple[np.ndarray, np.ndarray]:
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if 84 + 50 * count == len(data):  # binary STL: the size is exact
            rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                                count=count, offset=84)
            v = rec["v"].reshape(-1, 3).astype(float)
            return v, np.arange(len(v)).reshape(-1, 3)
    text = data.decode("utf-8", errors="replace")
    v = np.array([[float(x) for x in line.split()[1:4]] for line in text.splitlines()
                  if line.strip().startswith("vertex")], dtype=float).reshape(-1, 3)
    if len(v) == 0 or len(v) % 3:
        raise ValueError("not a binary or ASCII STL file")
    return v, np.arange(len(v)).reshape(-1, 3)


def _read_obj(data: bytes) -> Tuple[np.ndarray, np.ndarray]:
    vertices, faces = [], []
    for line in data.decode("utf-8", errors="replace").splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            vertices.append([float(x) for x in parts[1:4]])
        elif parts[0] == "f":
            idx = [int(p.split("/")[0]) for p in parts[1:]]
            idx = [i - 1 if i > 0 else len(vertices) + i for i in idx]
            faces += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]  # a fan per polygon
    if not vertices or not faces:
        raise ValueError("no vertices or faces in the OBJ file")
    return np.array(vertices, dtype=float), np.array(faces, dtype=np.int64)


def read_mesh_file(path: Path) -> Tuple[np.ndarray, np.ndarray]:
    """(vertices (n x 3), triangles (m x 3)) of an STL (binary or ASCII) or OBJ file."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise ValueError(f"{path.name}: the replay reads {', '.join(MESH_SUFFIXES)} meshes, not {suffix or 'this'}")
    data = path.read_bytes()
    vertices, faces = _read_stl(data) if suffix == ".stl" else _read_obj(data)
    if not np.all(np.isfinite(vertices)) or (faces.size and (faces.min() < 0 or faces.max() >= len(vertices))):
        raise ValueError(f"{path.name}: non-finite vertices or face indices out of range")
    return vertices, faces


# ---------------------------------------------------------------------- the arm
def _column_major(T: np.ndarray) -> List[float]:
    return _rounded(np.asarray(T).T, 6)


def _link_geometry(model: _core.RobotModel, link: str, urdf_path: Optional[str],
                   notes: List[str]) -> List[Dict[str, Any]]:
    shapes = []
    for shape in model.collision_shapes(link):
        entry = {"type": shape["type"], "pose": _column_major(shape["pose"]), "size": _rounded(shape["size"], 6)}
        if shape["type"] == "mesh":
            path = resolve_mesh_path(shape["mesh_filename"], urdf_path)
            if path is None:
                notes.append(f"link {link!r}: mesh {shape['mesh_filename']!r} not found; drawn by its body spheres")
                continue
            try:
                vertices, faces = read_mesh_file(path)
            except (ValueError, OSError) as exc:
                notes.append(f"link {link!r}: {exc}; drawn by its body spheres")
                continue
            vertices = vertices * np.asarray(shape["size"], dtype=float)  # a mesh's size is the URDF's scale
            entry.update(type="mesh", positions=_rounded(vertices), indices=faces.ravel().tolist())
        shapes.append(entry)
    return shapes


def scene_description(model: _core.RobotModel, scene: _core.Scene, belt: Optional[_core.BeltZone] = None,
                      urdf_path: Optional[str] = None, force_scale: float = 0.05) -> Dict[str, Any]:
    """The static scene of a replay as JSON-ready data; ``notes`` lists what could not be drawn as given."""
    notes: List[str] = []
    links = []
    names = list(model.link_names)
    spheres: List[List[Dict[str, Any]]] = [[] for _ in names]
    for s in scene.body_spheres:
        spheres[s.link].append({"center": _rounded(s.center, 6), "radius": round(float(s.radius), 6)})
    for i, name in enumerate(names):
        links.append({"name": name, "shapes": _link_geometry(model, name, urdf_path, notes), "spheres": spheres[i]})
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


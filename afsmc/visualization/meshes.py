"""Mesh workarounds for Meshcat's viewer (meshcat 0.3.2).

The viewer merges the sub-meshes of a Collada (.dae) file into one geometry with one
material per sub-mesh; a sub-mesh that itself has several materials (UR5's links do) leaves
an array where a material should be, and that part is not drawn. Such meshes are sent as
triangle meshes from the geometry Pinocchio already loaded, in the file's dominant colour.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any
from xml.etree import ElementTree

COLLADA = "{http://www.collada.org/2005/11/COLLADASchema}"
#: Colour of a mesh whose file gives none (RGBA).
DEFAULT_COLOR = (0.7, 0.7, 0.72, 1.0)
_PRIMITIVES = {f"{COLLADA}{tag}" for tag in ("triangles", "polylist", "polygons", "trifans", "tristrips")}


def _root(path: str) -> ElementTree.Element | None:
    try:
        return ElementTree.parse(path).getroot()
    except (OSError, ElementTree.ParseError):
        return None


def has_multi_material_mesh(path: str) -> bool:
    """True when a <mesh> of the Collada file has primitives with two or more materials."""
    root = _root(path)
    if root is None:
        return False
    for mesh in root.iter(f"{COLLADA}mesh"):
        materials = {p.get("material") for p in mesh if p.tag in _PRIMITIVES and p.get("material")}
        if len(materials) > 1:
            return True
    return False


def dominant_color(path: str) -> tuple[float, float, float, float]:
    """Diffuse colour of the material covering the most primitives of a Collada file (RGBA)."""
    root = _root(path)
    if root is None:
        return DEFAULT_COLOR
    weights: dict[str, int] = {}
    for prim in root.iter():
        symbol = prim.get("material")
        if prim.tag in _PRIMITIVES and symbol:
            weights[symbol] = weights.get(symbol, 0) + int(prim.get("count", "0") or 0)
    if not weights:
        return DEFAULT_COLOR
    symbol = max(weights, key=lambda s: weights[s])
    bound = {
        m.get("symbol"): (m.get("target") or "").lstrip("#") for m in root.iter(f"{COLLADA}instance_material")
    }
    material = next(
        (m for m in root.iter(f"{COLLADA}material") if m.get("id") == bound.get(symbol, symbol)), None
    )
    effect_ref = material.find(f"{COLLADA}instance_effect") if material is not None else None
    effect_id = (effect_ref.get("url") or "").lstrip("#") if effect_ref is not None else ""
    effect = next((e for e in root.iter(f"{COLLADA}effect") if e.get("id") == effect_id), None)
    color = effect.find(f".//{COLLADA}diffuse/{COLLADA}color") if effect is not None else None
    try:
        values = [float(x) for x in (color.text or "").split()] if color is not None else []
    except ValueError:
        values = []
    return (values[0], values[1], values[2], 1.0) if len(values) >= 3 else DEFAULT_COLOR


def viewer_geometry(visuals: Any) -> Any:
    """A copy of a Pinocchio GeometryModel whose Collada meshes the viewer can draw whole."""
    import numpy as np

    shown = visuals.copy()
    for obj in shown.geometryObjects:
        path = str(obj.meshPath)
        if Path(path).suffix.lower() == ".dae" and has_multi_material_mesh(path):
            obj.meshColor = np.array(dominant_color(path))
            obj.meshPath = ""  # Pinocchio then sends the triangles it loaded
    return shown

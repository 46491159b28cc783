"""Plausibility of one file alone: can each body of its drawn size have its inertia and COM.

A mass ``m`` inside a shape can have, about any axis through its centre of mass, a moment of
inertia of at most ``m * max d^2``, with ``d`` the distance of the shape's points from that axis
(all the mass at the farthest point). A declared principal moment above that bound is
impossible for the body as drawn: a typo, a wrong unit, or the tensor of another shape (the
report's files give a 0.015 m-radius pendulum the inertia of a 0.15 m-radius one). The check
uses each body's collision geometry (else its visual geometry) through trimesh, and reports the
solid shape's own moments at the same mass beside the bound. A body's centre of mass must lie
inside that geometry too: one outside it by more than :data:`COM_TOLERANCE` is flagged with
its distance (a COM written in the wrong frame, as the report's files do for the upper arm).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from ..exceptions import ModelFileError, ParameterError

TOLERANCE = 1.5
"""A principal moment is flagged above 1.5 x the bound. Drawn shapes approximate the real links
(pacro's are boxes and cylinders sized to them), so a ratio near 1 proves nothing; 1.5 separates
pacro's default preset (largest ratio 0.93, shoulder_yaw_link) from the report preset's
pendulum (50: the inertia of a 0.15 m-radius cylinder in a 0.015 m one). The report preset's
shoulder_yaw_link, whose tensor is about the link origin instead of the COM, reaches 1.19:
wrong, but within what approximate shapes leave open."""


COM_TOLERANCE = 0.01
"""A centre of mass is flagged more than 0.01 m outside its body's geometry [m]. Drawn shapes
approximate the real links; pacro's default preset keeps every COM inside its shapes, the
report preset's upper arm COM lies 0.21 m and its forearm COM 0.021 m outside them."""


@dataclass(frozen=True)
class BodyPlausibility:
    """One body's declared inertia against its geometry.

    Attributes:
        body: Link (URDF) or body (MJCF) name.
        mass: Declared mass [kg].
        moments: Declared principal moments about the COM [kg m^2].
        bound: Largest moment about each principal axis that the mass can have inside the
            geometry [kg m^2].
        solid: The solid geometry's own moments about the same axes at the same mass [kg m^2].
        ratio: Largest moment / bound [-].
        com_outside_m: Distance of the COM outside the geometry (0 inside) [m].
        plausible: ``ratio <= tolerance`` and ``com_outside_m <= COM_TOLERANCE``.
        description: One line for the report (each problem found, else the inertia ratio).
    """

    body: str
    mass: float
    moments: tuple[float, float, float]
    bound: tuple[float, float, float]
    solid: tuple[float, float, float]
    ratio: float
    com_outside_m: float
    plausible: bool
    description: str


@dataclass(frozen=True)
class PlausibilityReport:
    """Every checkable body of a file.

    Attributes:
        source: The file.
        bodies: One entry per body with mass and geometry.
        skipped: Bodies with mass but no usable geometry, with the reason.
        tolerance: Ratio above which a body is implausible.
    """

    source: str
    bodies: tuple[BodyPlausibility, ...]
    skipped: tuple[str, ...]
    tolerance: float

    @property
    def passed(self) -> bool:
        """Every body's inertia is possible for its geometry."""
        return all(b.plausible for b in self.bodies)


def _shape(kind: str, size: tuple[float, ...], transform: np.ndarray) -> trimesh.Trimesh:
    if kind == "box":
        mesh = trimesh.creation.box(extents=size)
    elif kind == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=size[0])
    elif kind == "cylinder":
        mesh = trimesh.creation.cylinder(radius=size[0], height=size[1], sections=64)
    elif kind == "capsule":
        mesh = trimesh.creation.capsule(radius=size[0], height=size[1], count=(32, 32))
    elif kind == "ellipsoid":
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
        mesh.apply_scale(size)
    else:
        raise ValueError(kind)
    mesh.apply_transform(transform)
    return mesh


def com_outside(com: np.ndarray, meshes: list[trimesh.Trimesh]) -> float:
    """Distance of ``com`` outside the union of ``meshes`` (0 if inside any) [m].

    A mesh that is not watertight is replaced by its convex hull.
    """
    outside = np.inf
    point = np.asarray(com, dtype=float).reshape(1, 3)
    for mesh in meshes:
        solid = mesh if mesh.is_watertight else mesh.convex_hull
        signed = float(trimesh.proximity.signed_distance(solid, point)[0])  # > 0 inside
        if signed >= 0:
            return 0.0
        outside = min(outside, -signed)
    return float(outside)


def judge_body(name: str, mass: float, com: np.ndarray, inertia: np.ndarray,
               meshes: list[trimesh.Trimesh], tolerance: float = TOLERANCE
               ) -> BodyPlausibility:  # fmt: skip
    """Compare one body's declared inertia (about ``com``, body frame) with its geometry."""
    moments, axes = np.linalg.eigh(np.asarray(inertia, dtype=float))
    points = np.vstack([m.vertices for m in meshes]) - com
    bound, solid = [], []
    combined = trimesh.util.concatenate(meshes) if len(meshes) > 1 else meshes[0]
    volume = abs(combined.volume) if combined.is_volume else 0.0
    solid_tensor = None
    if volume > 0:
        combined = combined.copy()
        combined.density = mass / volume
        solid_tensor = combined.moment_inertia  # about its own centre of mass
    for k in range(3):
        a = axes[:, k]
        d2 = np.einsum("ij,ij->i", points, points) - (points @ a) ** 2
        bound.append(mass * float(d2.max()))
        solid.append(float(a @ solid_tensor @ a) if solid_tensor is not None else float("nan"))
    ratios = [m / b if b > 0 else (0.0 if m <= 0 else np.inf) for m, b in zip(moments, bound,
                                                                               strict=True)]
    ratio = float(max(ratios))
    k = int(np.argmax(ratios))
    desc = (f"body {name}: principal moment {moments[k]:.4g} kg m^2 is {ratio:.3g} x the "
            f"largest a {mass:.4g} kg mass inside its geometry can have ({bound[k]:.4g}; the "
            f"solid shape: {solid[k]:.4g})")  # fmt: skip
    outside = com_outside(com, meshes)
    com_ok = outside <= COM_TOLERANCE
    if not com_ok:
        where = ", ".join(f"{v:.4g}" for v in com)
        com_desc = (f"body {name}: centre of mass ({where}) m lies {outside:.3g} m outside its "
                    f"geometry (tolerance {COM_TOLERANCE:g} m)")  # fmt: skip
        desc = com_desc if ratio <= tolerance else f"{desc}; {com_desc[len(name) + 7:]}"
    return BodyPlausibility(name, float(mass), tuple(float(m) for m in moments),
                            tuple(bound), tuple(solid), ratio, outside,
                            ratio <= tolerance and com_ok, desc)  # fmt: skip


def check_urdf(path: str | os.PathLike, tolerance: float = TOLERANCE) -> PlausibilityReport:
    """Check every link of a URDF that has mass and collision (else visual) geometry.

    Raises:
        ModelFileError: Missing or malformed file.
    """
    import yourdfpy

    path = Path(path)
    if not path.is_file():
        raise ModelFileError(str(path), "no such file")
    try:
        robot = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False,
                                   load_collision_meshes=False)  # fmt: skip
    except Exception as e:  # yourdfpy raises many kinds on a bad file
        raise ModelFileError(str(path), f"cannot read the URDF ({e})") from e
    bodies, skipped = [], []
    for link in robot.robot.links:
        inertial = link.inertial
        if inertial is None or not inertial.mass or inertial.mass <= 0:
            continue
        meshes, problems = [], []
        for g in link.collisions or link.visuals:
            geom, tf = g.geometry, np.eye(4) if g.origin is None else np.asarray(g.origin)
            try:
                if geom.box is not None:
                    meshes.append(_shape("box", tuple(geom.box.size), tf))
                elif geom.cylinder is not None:
                    meshes.append(_shape("cylinder", (geom.cylinder.radius,
                                                      geom.cylinder.length), tf))  # fmt: skip
                elif geom.sphere is not None:
                    meshes.append(_shape("sphere", (geom.sphere.radius,), tf))
                elif geom.mesh is not None:
                    mesh = _load_mesh(path, geom.mesh.filename)
                    if geom.mesh.scale is not None:
                        mesh.apply_scale(geom.mesh.scale)
                    mesh.apply_transform(tf)
                    meshes.append(mesh)
            except (OSError, ValueError) as e:
                problems.append(str(e))
        if not meshes:
            skipped.append(f"{link.name}: no usable geometry" +
                           (f" ({problems[0]})" if problems else ""))  # fmt: skip
            continue
        origin = np.eye(4) if inertial.origin is None else np.asarray(inertial.origin)
        rot = origin[:3, :3]
        inertia_body = rot @ np.asarray(inertial.inertia) @ rot.T  # in the link frame
        bodies.append(judge_body(link.name, inertial.mass, origin[:3, 3], inertia_body, meshes,
                                 tolerance))  # fmt: skip
    return PlausibilityReport(str(path), tuple(bodies), tuple(skipped), tolerance)


def _load_mesh(urdf: Path, filename: str) -> trimesh.Trimesh:
    name = filename.removeprefix("file://")
    if name.startswith("package://"):
        rest = name.removeprefix("package://")
        candidates = [urdf.parent / rest, *(p / rest for p in urdf.parents)]
        candidates += [p / rest.split("/", 1)[1] for p in urdf.parents if "/" in rest]
    else:
        candidates = [urdf.parent / name, Path(name)]
    for c in candidates:
        if c.is_file():
            mesh = trimesh.load(str(c), force="mesh")
            return mesh
    raise OSError(f"mesh {filename} not found")


def check_mjcf(path: str | os.PathLike, tolerance: float = TOLERANCE) -> PlausibilityReport:
    """Check every body of an MJCF that has mass and collision (else any) geoms.

    Raises:
        ModelFileError: Missing, malformed or not compiling.
    """
    from ..models import load_mujoco_xml

    if not tolerance > 0:
        raise ParameterError("tolerance", tolerance, "> 0")
    return check_mj_model(load_mujoco_xml(path), str(path), tolerance)


def check_mj_model(mm, source: str, tolerance: float = TOLERANCE) -> PlausibilityReport:
    """Check every body of a compiled ``mujoco.MjModel`` (see :func:`check_mjcf`)."""
    import mujoco

    kinds = {int(mujoco.mjtGeom.mjGEOM_BOX): "box", int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
             int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
             int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
             int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid"}  # fmt: skip
    bodies, skipped = [], []
    for b in range(1, mm.nbody):
        mass = float(mm.body_mass[b])
        if mass <= 0:
            continue
        geoms = [g for g in range(mm.ngeom) if mm.geom_bodyid[g] == b]
        collide = [g for g in geoms if mm.geom_contype[g] or mm.geom_conaffinity[g]]
        meshes = []
        for g in collide or geoms:
            tf = np.eye(4)
            tf[:3, :3] = _quat_matrix(mm.geom_quat[g])
            tf[:3, 3] = mm.geom_pos[g]
            t = int(mm.geom_type[g])
            size = mm.geom_size[g]
            if t == int(mujoco.mjtGeom.mjGEOM_MESH):
                mid = int(mm.geom_dataid[g])
                start, count = mm.mesh_vertadr[mid], mm.mesh_vertnum[mid]
                fstart, fcount = mm.mesh_faceadr[mid], mm.mesh_facenum[mid]
                mesh = trimesh.Trimesh(mm.mesh_vert[start:start + count],
                                       mm.mesh_face[fstart:fstart + fcount])  # fmt: skip
                mesh.apply_transform(tf)
                meshes.append(mesh)
            elif t in kinds:
                dims = {"box": tuple(2 * size), "sphere": (size[0],),
                        "cylinder": (size[0], 2 * size[1]), "capsule": (size[0], 2 * size[1]),
                        "ellipsoid": tuple(size)}[kinds[t]]  # fmt: skip
                meshes.append(_shape(kinds[t], dims, tf))
        name = mm.body(b).name or f"body#{b}"
        if not meshes:
            skipped.append(f"{name}: no usable geometry")
            continue
        rot = _quat_matrix(mm.body_iquat[b])
        inertia = rot @ np.diag(mm.body_inertia[b]) @ rot.T
        bodies.append(judge_body(name, mass, np.asarray(mm.body_ipos[b]), inertia, meshes,
                                 tolerance))  # fmt: skip
    return PlausibilityReport(source, tuple(bodies), tuple(skipped), tolerance)


def _quat_matrix(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = (float(v) for v in quat)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip

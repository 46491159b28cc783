"""Generate, write and load the model files of a setup, in memory or on disk."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from .._io import write_atomic
from ..exceptions import ModelFileError
from .configurations import configurations_for
from .mjcf import MjcfOptions, to_mjcf, to_scene_mjcf
from .urdf import to_urdf

if TYPE_CHECKING:  # imported where used: loading the model package stays light
    import pinocchio
from .wam import WamParams, build_wam


@dataclass(frozen=True)
class ModelFiles:
    """The generated text of one setup.

    Attributes:
        name: Model name (file stem).
        urdf: URDF text.
        mjcf: Robot MJCF text.
        scene: Scene MJCF text, which includes ``mjcf_filename``.
    """

    name: str
    urdf: str
    mjcf: str
    scene: str

    @property
    def urdf_filename(self) -> str:
        """File name of the URDF."""
        return f"{self.name}.urdf"

    @property
    def mjcf_filename(self) -> str:
        """File name of the robot MJCF."""
        return f"{self.name}.xml"

    @property
    def scene_filename(self) -> str:
        """File name of the scene MJCF."""
        return f"scene_{self.name}.xml"


def generate(params: WamParams | None = None, options: MjcfOptions | None = None) -> ModelFiles:
    """Generate URDF, robot MJCF and scene MJCF of a setup from one description.

    Args:
        params: Model parameters (default: ``WamParams()``).
        options: MJCF simulation options.

    Returns:
        The three texts.
    """
    p = params or WamParams()
    robot = build_wam(p)
    keys = {c.name: c.q for c in configurations_for(p.mount)}
    mjcf = to_mjcf(robot, keys, options)
    files = ModelFiles(robot.name, to_urdf(robot), mjcf, "")
    scene = to_scene_mjcf(files.mjcf_filename, robot.name)
    return ModelFiles(robot.name, files.urdf, mjcf, scene)


def write_model_files(files: ModelFiles, out_dir: str | os.PathLike) -> list[Path]:
    """Write the three files of a setup into ``out_dir``.

    Returns:
        The paths written, URDF, robot MJCF, scene MJCF.
    """
    out = Path(out_dir)
    written = []
    for name, text in (
        (files.urdf_filename, files.urdf),
        (files.mjcf_filename, files.mjcf),
        (files.scene_filename, files.scene),
    ):
        write_atomic(out / name, text)
        written.append(out / name)
    return written


def _urdf_armature(text: str, source: str) -> dict[str, float]:
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise ModelFileError(source, f"malformed XML: {e}") from e
    if root.tag != "robot":
        raise ModelFileError(source, f"not a URDF: root element is <{root.tag}>, not <robot>")
    arm = {}
    for joint in root.iter("joint"):
        dyn = joint.find("dynamics")
        if dyn is not None and "armature" in dyn.attrib:
            arm[joint.get("name", "")] = float(dyn.get("armature"))
    return arm


def load_pinocchio_urdf(urdf: str | os.PathLike, *, is_text: bool = False) -> pinocchio.Model:
    """Build a Pinocchio model from a URDF file or text.

    Applies pacro's ``armature`` attribute of ``<dynamics>`` (URDF has no armature field).

    Args:
        urdf: A path, or the URDF text when ``is_text`` is true.
        is_text: Whether ``urdf`` is the document itself.

    Returns:
        ``pinocchio.Model``.

    Raises:
        ModelFileError: Missing file, malformed XML or a URDF Pinocchio rejects.
    """
    import pinocchio as pin

    source = "<string>" if is_text else str(urdf)
    if is_text:
        text = str(urdf)
    else:
        path = Path(urdf)
        if not path.is_file():
            raise ModelFileError(source, "no such file")
        text = path.read_text()
    armature = _urdf_armature(text, source)
    try:
        model = pin.buildModelFromXML(text)
    except (RuntimeError, ValueError) as e:
        message = "; ".join(line.strip() for line in str(e).splitlines() if line.strip())
        raise ModelFileError(source, f"Pinocchio rejects the URDF: {message}") from e
    for name, value in armature.items():
        if model.existJointName(name):
            jid = model.getJointId(name)
            model.armature[model.idx_vs[jid]] = value
    return model


def load_mujoco_xml(mjcf: str | os.PathLike, *, is_text: bool = False, assets=None):
    """Compile an MJCF file or text into a ``mujoco.MjModel``.

    Raises:
        ModelFileError: Missing file, malformed XML or an MJCF that does not compile.
    """
    import mujoco

    source = "<string>" if is_text else str(mjcf)
    if not is_text and not Path(mjcf).is_file():
        raise ModelFileError(source, "no such file")
    try:
        ET.fromstring(str(mjcf)) if is_text else ET.parse(str(mjcf))
    except ET.ParseError as e:
        raise ModelFileError(source, f"malformed XML: {e}") from e
    try:
        if is_text:
            return mujoco.MjModel.from_xml_string(str(mjcf), assets or {})
        return mujoco.MjModel.from_xml_path(str(mjcf))
    except ValueError as e:
        message = "; ".join(line.strip() for line in str(e).splitlines() if line.strip())
        raise ModelFileError(source, f"MuJoCo cannot compile it: {message}") from e


def load_pinocchio(params: WamParams | None = None):
    """The Pinocchio model of a setup, generated in memory."""
    return load_pinocchio_urdf(generate(params).urdf, is_text=True)


def load_mujoco(
    params: WamParams | None = None, *, scene: bool = False, options: MjcfOptions | None = None
):
    """The MuJoCo model of a setup (robot only, or with the scene), generated in memory."""
    files = generate(params, options)
    if not scene:
        return load_mujoco_xml(files.mjcf, is_text=True)
    return load_mujoco_xml(
        files.scene, is_text=True, assets={files.mjcf_filename: files.mjcf.encode()}
    )

"""MJCF from a URDF through MuJoCo's own URDF importer (for validating third-party robots)."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco

from ..exceptions import ModelFileError


def mjcf_from_urdf(urdf: str | os.PathLike) -> str:
    """Convert a URDF into MJCF text with MuJoCo's URDF importer.

    Visual and collision geometry is removed first (meshes behind ``package://`` paths are not
    needed to compare dynamics), and the importer is told to keep every link as a body
    (``fusestatic="false"``) and not to alter inertias (``balanceinertia="false"``). MuJoCo's
    XML writer keeps 6 significant digits, so the result differs from the URDF at that level.

    Args:
        urdf: Path of the URDF.

    Returns:
        The MJCF document.

    Raises:
        ModelFileError: Missing or malformed file, or one MuJoCo cannot import.
    """
    path = Path(urdf)
    if not path.is_file():
        raise ModelFileError(str(path), "no such file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise ModelFileError(str(path), f"malformed XML: {e}") from e
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    for old in root.findall("mujoco"):
        root.remove(old)
    ext = ET.SubElement(root, "mujoco")
    ET.SubElement(ext, "compiler", fusestatic="false", balanceinertia="false",
                  discardvisual="true")  # fmt: skip
    try:
        spec = mujoco.MjSpec.from_string(ET.tostring(root, encoding="unicode"))
        spec.compile()
        return spec.to_xml()
    except ValueError as e:
        raise ModelFileError(str(path), f"MuJoCo cannot import it: {str(e).strip()}") from e

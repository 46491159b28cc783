"""Each arm link's COM and principal moments in pacro's frames, beside other WAM models'.

Run: python benchmarks/inertials_crosscheck.py [--mjcf NAME=PATH ...] [--openrave PATH]

Sources (public; bring your own copies, nothing of them is in this repository):
- ``--mjcf lab-juggling=.../robot_description/wam4/juggling_wam_4dof_2balls.xml`` (the lab's
  WAM-4 MuJoCo model, repository kploeger/mujoco_robots, commit 65b8596, meshes from its HEAD);
- ``--mjcf lab-ip2=.../src/wam/without_sensors_sites/rot_wam_pend_0.374.xml`` (the lab's later
  model of the rig, repository Flo-Wo/IP2-Pendulum-Acrobatics);
- ``--openrave .../src/robots/wam4.kinbody.xml`` (OpenRAVE's WAM-4, repository
  rdiankov/openrave: independent of the lab).

An MJCF is compiled by MuJoCo. Its four arm hinges are matched to pacro's (sign and offset per
joint, chosen where the joint anchors and axes of both models coincide after one rigid
registration of their worlds, at five random configurations); each arm body's COM is then
expressed in pacro's link frame and its principal moments (frame-free) compared. OpenRAVE's
body frames are Barrett's DH frames (the script composes its translations and rotations and
checks that against the DH chain), so its values map into pacro's frames by the same
transforms as the specification's. Writes ``benchmarks/results/inertials_crosscheck.md``.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
from _record import record

from pacro.models import _barrett, load_pinocchio, preset_params

MODEL = load_pinocchio(preset_params("default", "standard"))
LINK_FRAMES = [MODEL.getFrameId(n) for n in _barrett.LINKS]
SHORT = ("L1 shoulder_yaw", "L2 shoulder_pitch", "L3 upper_arm", "L4 forearm")


def _pacro(q: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """Joint anchors (world) and link frames of pacro at arm angles ``q``."""
    data = MODEL.createData()
    full = np.zeros(MODEL.nq)
    full[:4] = q
    pin.framesForwardKinematics(MODEL, data, full)
    anchors = np.array([data.oMi[j].translation for j in range(1, 5)])
    return anchors, [data.oMf[f].homogeneous.copy() for f in LINK_FRAMES]


def _pacro_axes(q: np.ndarray) -> np.ndarray:
    """World joint axes from pacro's model via its motion subspace."""
    data = MODEL.createData()
    full = np.zeros(MODEL.nq)
    full[:4] = q
    pin.forwardKinematics(MODEL, data, full)
    pin.computeJointJacobians(MODEL, data, full)
    jac = pin.getJointJacobian(MODEL, data, 4, pin.ReferenceFrame.WORLD)
    return jac[3:, :4].T  # angular part: axis of each arm joint in the world


def _kabsch(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Rotation R and translation t with R a + t ~ b; RMS residual."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1, 1, d]) @ u.T
    t = cb - r @ ca
    return r, t, float(np.sqrt(np.mean(np.sum((a @ r.T + t - b) ** 2, axis=1))))


def _mjcf_rows(path: Path) -> list[dict]:
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE][:4]
    bodies = [int(m.jnt_bodyid[j]) for j in hinges]
    rng = np.random.default_rng(0)
    qs = rng.uniform(-1.0, 1.0, (5, 4))

    def lines(q_src, q):
        """Joint axis lines (point, unit direction) of the source and of pacro."""
        d.qpos[:] = 0
        for j, v in zip(hinges, q_src, strict=True):
            d.qpos[m.jnt_qposadr[j]] = v
        mujoco.mj_kinematics(m, d)
        anchors, _ = _pacro(q)
        return (d.xanchor[hinges].copy(), d.xaxis[hinges].copy(), anchors,
                _pacro_axes(q))

    def register(all_lines):
        """Rigid map of the source world onto pacro's: joint axes as lines, not points (a
        hinge's anchor may sit anywhere on its axis)."""
        src_p = np.vstack([a for a, _, _, _ in all_lines])
        src_a = np.vstack([b for _, b, _, _ in all_lines])
        dst_p = np.vstack([c for _, _, c, _ in all_lines])
        dst_a = np.vstack([e for _, _, _, e in all_lines])
        r, t, _ = _kabsch(np.vstack([src_p, src_p + src_a]), np.vstack([dst_p, dst_p + dst_a]))
        for _ in range(30):  # move each source point along its own axis to pacro's axis
            p, a = src_p @ r.T + t, src_a @ r.T
            w = p - dst_p
            b_, dd, e = np.sum(a * dst_a, 1), np.sum(a * w, 1), np.sum(dst_a * w, 1)
            den = np.where(np.abs(1 - b_**2) > 1e-9, 1 - b_**2, 1.0)
            s_ = np.where(np.abs(1 - b_**2) > 1e-9, (b_ * e - dd) / den, -dd)
            moved = src_p + s_[:, None] * src_a
            # ... and pair it with its projection on pacro's axis.
            along = ((moved @ r.T + t - dst_p) * dst_a).sum(1)[:, None]
            target = dst_p + along * dst_a
            r, t, _ = _kabsch(np.vstack([moved, moved + src_a]),
                              np.vstack([target, target + dst_a]))
        p, a = src_p @ r.T + t, src_a @ r.T
        w = p - dst_p
        off_line = w - (w * dst_a).sum(1)[:, None] * dst_a
        res = float(np.sqrt(np.mean(np.sum(off_line**2, 1)) + np.mean(np.sum((a - dst_a)**2, 1))))
        return r, t, res

    best = None
    for signs in itertools.product((1, -1), repeat=4):
        for offsets in itertools.product((0.0, np.pi / 2, -np.pi / 2, np.pi), repeat=4):
            r, t, res = register([lines(np.array(signs) * q + offsets, q) for q in qs])
            # Ties are symmetric placements (J1 and J2 turned by pi): prefer zero offsets.
            key = (round(res, 6), float(np.abs(offsets).sum()))
            if best is None or key < best[0]:
                best = (key, signs, offsets, r, t, res)
    _, signs, offsets, r, t, res = best
    q = qs[0]
    lines(np.array(signs) * q + offsets, q)
    _, frames = _pacro(q)
    rows = []
    for i, b in enumerate(bodies):
        com_world = r @ d.xipos[b] + t
        com_link = np.linalg.inv(frames[i]) @ np.append(com_world, 1.0)
        rows.append({"link": SHORT[i], "mass": float(m.body_mass[b]), "com": com_link[:3].tolist(),
                     "moments": sorted(float(v) for v in m.body_inertia[b]),
                     "registration_m": res, "signs": list(signs),
                     "offsets": [float(o) for o in offsets]})  # fmt: skip
    return rows


def _openrave_rows(path: Path) -> list[dict]:
    root = ET.parse(path).getroot()
    poses, rows = {}, []
    dh = _barrett.dh_frames(np.zeros(4), np.eye(4))
    for body in root.iter("Body"):
        name = body.get("name")
        parent = body.findtext("offsetfrom")
        pose = poses.get(parent, np.eye(4)).copy() if parent else np.eye(4)
        step = np.eye(4)
        text = body.findtext("Translation") or body.findtext("translation")
        if text:
            step[:3, 3] = [float(v) for v in text.split()]
        axis = body.findtext("rotationaxis")
        if axis:
            *a, angle = (float(v) for v in axis.split())
            step[:3, :3] = pin.AngleAxis(np.radians(angle), np.array(a) / np.linalg.norm(a)
                                         ).matrix()  # fmt: skip
        poses[name] = pose @ step
        if name in ("wam1", "wam2", "wam3", "wam4"):
            i = int(name[-1]) - 1
            relative = np.linalg.inv(poses["wam1"]) @ poses[name]
            expected = np.linalg.inv(dh[0]) @ dh[i]
            mass_el = body.find("mass")
            values = [float(v) for v in mass_el.findtext("inertia").split()]
            inertia = np.array(values).reshape(3, 3)
            com_spec = np.array([float(v) for v in mass_el.findtext("com").split()])
            rot, offset = (np.asarray(v) for v in _barrett.SPEC_TO_LINK[i])
            rows.append({"link": SHORT[i], "mass": float(mass_el.findtext("total")),
                         "com": (rot @ com_spec + offset).tolist(),
                         "moments": sorted(np.linalg.eigvalsh(inertia).tolist()),
                         "frame_is_dh": bool(np.allclose(relative, expected, atol=1e-9))})
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mjcf", action="append", default=[], metavar="NAME=PATH")
    parser.add_argument("--openrave", type=Path, default=None)
    args = parser.parse_args()
    sources: dict[str, list[dict]] = {}
    pacro_rows = []
    for i, (mass, com, six) in enumerate(_barrett.link_inertials()):
        pacro_rows.append({"link": SHORT[i], "mass": mass, "com": list(com),
                           "moments": sorted(np.linalg.eigvalsh(_barrett._matrix(six)).tolist())})
    sources["pacro (Barrett spec, mapped)"] = pacro_rows
    try:
        for item in args.mjcf:
            name, sep, path = item.partition("=")
            if not sep:
                parser.error(f"--mjcf {item!r}: give NAME=PATH")
            sources[name] = _mjcf_rows(Path(path))
        if args.openrave is not None:
            sources["openrave"] = _openrave_rows(args.openrave)
    except (OSError, ValueError, ET.ParseError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    lines = ["| link | source | mass [kg] | COM in pacro's link frame [m] | distance to pacro's "
             "COM [m] | principal moments [kg m^2] | largest moment difference |",
             "|---|---|---|---|---|---|---|"]
    for i, link in enumerate(SHORT):
        ref = pacro_rows[i]
        for name, rows in sources.items():
            r = rows[i]
            dist = float(np.linalg.norm(np.subtract(r["com"], ref["com"])))
            dm = max(abs(a - b) / b for a, b in zip(r["moments"], ref["moments"], strict=True))
            lines.append(f"| {link} | {name} | {r['mass']:.4f} | ("
                         + ", ".join(f"{v:.4f}" for v in r["com"]) + f") | {dist:.4f} | "
                         + ", ".join(f"{v:.5f}" for v in r["moments"]) + f" | {100 * dm:.1f} % |")
    notes = []
    for name, rows in sources.items():
        if "registration_m" in rows[0]:
            notes.append(f"{name}: joints matched with signs {rows[0]['signs']} and offsets "
                         f"{[round(o, 3) for o in rows[0]['offsets']]} rad; anchors and axes "
                         f"registered to {rows[0]['registration_m']:.1e} m RMS")
        if "frame_is_dh" in rows[0]:
            notes.append(f"{name}: body frames are Barrett's DH frames: "
                         f"{all(r['frame_is_dh'] for r in rows)}")
    text = "\n".join(lines) + "\n\n" + "\n".join(f"- {n}" for n in notes)
    command = "python benchmarks/inertials_crosscheck.py" + "".join(
        f" --mjcf {m.split('=')[0]}=PATH" for m in args.mjcf) + (
        " --openrave PATH" if args.openrave else "")
    record("inertials_crosscheck", [{"source": k, "rows": v} for k, v in sources.items()],
           text, command)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""One-off cross-check data for mechgen/cli/tests/mjcf_import.rs: the world
poses of every body and site of the test models, from MuJoCo's
mj_kinematics, at qpos0 and at random qpos (seeded), written to poses.json.

Run from the repository root:  pip install mujoco;  python3 mechgen/cli/tests/mjcf/mujoco_poses.py

Joint values are given in mechgen's terms (MuJoCo's qpos for hinges and
slides; a ball joint's three angles about x, y, z of its frame, turned into
the quaternion qx qy qz); names are made identifiers as the importer does.
Meshes and assets are dropped before loading (they do not move anything).
"""
import json
import re
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

MODELS = [
    {"file": "mechanisms/mjcf/cassie.xml", "tips": ["left-foot"],
     "lock": ["left-shin", "left-heel-spring"]},
    {"file": "mechgen/tests/mjcf/every_form.xml", "tips": ["tool", "strut_end"], "lock": []},
    # the drivers' coupling is dropped on the Rust side (mimic joints are not
    # in the format yet); here both drivers take independent values
    {"file": "mechanisms/mjcf/2f85.xml", "tips": ["right_pad", "left_pad"], "lock": [],
     "uncoupled": True},
]


def ident(name):
    s = re.sub(r"[^A-Za-z0-9_]", "_", name)
    return s if re.match(r"[A-Za-z_]", s) and s != "_" else "j_" + s


def kinematic_xml(path):
    root = ET.parse(path).getroot()
    for parent in root.iter():
        for child in list(parent):
            if child.tag == "asset" or (child.tag == "geom" and "mesh" in child.attrib):
                parent.remove(child)
    return ET.tostring(root, encoding="unicode")


def axis_quat(axis, a):
    return np.concatenate([[np.cos(a / 2)], np.sin(a / 2) * np.asarray(axis, float)])


def quat_mul(a, b):
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def main():
    rng = np.random.default_rng(23)
    out = []
    for spec in MODELS:
        m = mujoco.MjModel.from_xml_string(kinematic_xml(spec["file"]))
        d = mujoco.MjData(m)
        cases = []
        for case in range(5):
            qpos = m.qpos0.copy()
            q = {}
            for j in range(m.njnt):
                name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
                kind = m.jnt_type[j]
                adr = m.jnt_qposadr[j]
                if kind == mujoco.mjtJoint.mjJNT_FREE or name in spec["lock"]:
                    continue
                if kind == mujoco.mjtJoint.mjJNT_BALL:
                    angles = rng.uniform(-0.5, 0.5, 3) if case else np.zeros(3)
                    quat = quat_mul(quat_mul(axis_quat([1, 0, 0], angles[0]),
                                             axis_quat([0, 1, 0], angles[1])),
                                    axis_quat([0, 0, 1], angles[2]))
                    qpos[adr:adr + 4] = quat
                    for s, a in zip("xyz", angles):
                        q[ident(name) + "_" + s] = float(a)
                else:
                    span = 0.5 if kind == mujoco.mjtJoint.mjJNT_HINGE else 0.05
                    value = m.qpos0[adr] + (rng.uniform(-span, span) if case else 0.0)
                    qpos[adr] = value
                    q[ident(name)] = float(value)
            d.qpos[:] = qpos
            mujoco.mj_kinematics(m, d)
            poses = {}
            for b in range(1, m.nbody):
                name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b)
                poses[ident(name)] = list(d.xpos[b]) + list(d.xmat[b])
            for s in range(m.nsite):
                name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SITE, s)
                poses[ident(name)] = list(d.site_xpos[s]) + list(d.site_xmat[s])
            cases.append({"q": q, "poses": poses})
        out.append({**spec, "cases": cases})
    with open("mechgen/cli/tests/mjcf/poses.json", "w") as f:
        json.dump({"mujoco": mujoco.__version__, "models": out}, f, indent=1)
        f.write("\n")


main()

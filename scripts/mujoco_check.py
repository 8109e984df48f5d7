"""The declared closed-loop models checked in an independent simulator (MuJoCo).

`hybrid mjcf` writes the lower mechanism and the whole manipulator as MJCF; this script locks
their actives at the values of the article's Section 5.2 example (Eq. 69) by joint equalities
(the MJCF's position actuators switched off: a lock is exact at rest), starts the passive joints
0.05 rad off a closed-form forward solution, lets the loops settle, and compares the joints with
that solution (`hybrid fk --json`), the loops' closure, the platform's pose with the forward
kinematics' and the joints with the inverse kinematics of that pose (`hybrid ik --json`); then
it commands the samples of the Section 5.3 trajectory one after another. The Delta robot
(`delta.dh`, declared as limbs and rods) settles with its shoulders locked, against its
closed-form forward kinematics (`hybrid delta`). Exit status 1 when an agreement is worse
than 1e-9 (rad, cm, mm).

    python scripts/mujoco_check.py "$(scripts/cargo-bin hybrid)" generated/models
"""
import csv
import json
import subprocess
import sys
import tempfile

import mujoco
import numpy as np

ACTIVE = {"theta2": 1.0471975511965976, "L2": 49.0, "L3": 81.0, "L4": 60.0, "L5": 59.0, "L6": 70.0}
OFF = 0.05


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def aim_legs(m, d):
    """Points each leg's ball at its far point and sets the slide to the distance."""
    mujoco.mj_kinematics(m, d)
    for k in range(m.neq):
        if m.eq_type[k] != mujoco.mjtEq.mjEQ_CONNECT or m.eq_objtype[k] != mujoco.mjtObj.mjOBJ_SITE:
            continue
        tip, target = m.eq_obj1id[k], m.eq_obj2id[k]
        leg = m.site(tip).name[: -len("_tip")]
        ball = m.joint(leg + "_ball")
        # a leg slides to the distance; a rod (no slide) keeps its length, the loop open
        slide = m.joint(leg) if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, leg) >= 0 else None
        body = m.body(leg + "_ball")
        start = d.xpos[body.id]
        v = d.site_xpos[target] - start
        length = np.linalg.norm(v)
        # the ball body's frame before its joint turns: parent's rotation times its own quat
        parent = m.body_parentid[body.id]
        r_parent = d.xmat[parent].reshape(3, 3)
        r_body = np.zeros(9)
        mujoco.mju_quat2Mat(r_body, m.body_quat[body.id])
        local = (r_parent @ r_body.reshape(3, 3)).T @ (v / length)
        axis = np.cross([0.0, 0.0, 1.0], local)
        s, c = np.linalg.norm(axis), local[2]
        angle = np.arctan2(s, c)
        q = np.array([1.0, 0.0, 0.0, 0.0]) if s < 1e-15 else np.concatenate(
            [[np.cos(angle / 2)], np.sin(angle / 2) * axis / s])
        d.qpos[ball.qposadr[0]: ball.qposadr[0] + 4] = q
        if slide is not None:
            d.qpos[slide.qposadr[0]] = length
    mujoco.mj_kinematics(m, d)


def settle(m, d, seconds=10.0):
    """Steps until the joints stop moving (every speed below 1e-12); returns the simulated
    time."""
    steps = int(seconds / m.opt.timestep)
    for k in range(steps):
        mujoco.mj_step(m, d)
        if k % 1000 == 999 and np.max(np.abs(d.qvel)) < 1e-12:
            return (k + 1) * m.opt.timestep
    return steps * m.opt.timestep


def closure(m, d):
    """The largest gap of a connect equality (cm)."""
    mujoco.mj_kinematics(m, d)
    gaps = [np.linalg.norm(d.site_xpos[m.eq_obj1id[k]] - d.site_xpos[m.eq_obj2id[k]])
            for k in range(m.neq) if m.eq_type[k] == mujoco.mjtEq.mjEQ_CONNECT]
    return max(gaps)


def build(hybrid, models, name, active=ACTIVE):
    """The model with its actives locked by joint equalities (stiffer and exacter than the
    position actuators, which are switched off); the lock of each active by name."""
    with tempfile.TemporaryDirectory() as tmp:
        path = f"{tmp}/{name}.xml"
        run([hybrid, "mjcf", f"{models}/{name}.dh", "--out", path])
        xml = open(path).read()
    actuated = [a for a in active if f'<position name="{a}"' in xml]
    locks = "".join(f'    <joint joint1="{a}" polycoef="{active[a]!r} 0 0 0 0"/>\n' for a in actuated)
    m = mujoco.MjModel.from_xml_string(xml.replace("  </equality>", locks + "  </equality>"))
    m.actuator_gainprm[:, 0] = 0.0
    m.actuator_biasprm[:, 1] = 0.0
    lock = {m.joint(m.eq_obj1id[k]).name: k for k in range(m.neq)
            if m.eq_type[k] == mujoco.mjtEq.mjEQ_JOINT and m.eq_obj2id[k] < 0}
    return m, mujoco.MjData(m), lock


def place(m, d, lock, active, solution, passive, off):
    """The passive joints `off` a forward solution, the actives at their values, the legs
    aimed at their far points with their commanded lengths (the loops open by `off`)."""
    for j in passive:
        d.qpos[m.joint(j).qposadr[0]] = solution[j] + off
    for a in lock:
        d.qpos[m.joint(a).qposadr[0]] = active[a]
    # coupled second hinges (the -theta5 rows) start with their first
    for k in range(m.neq):
        if m.eq_type[k] == mujoco.mjtEq.mjEQ_JOINT and m.eq_obj2id[k] >= 0:
            a, b = m.joint(m.eq_obj1id[k]), m.joint(m.eq_obj2id[k])
            d.qpos[a.qposadr[0]] = d.qpos[b.qposadr[0]]
    aim_legs(m, d)
    for a in lock:
        d.qpos[m.joint(a).qposadr[0]] = active[a]


def check(hybrid, models, name, passive, tolerance):
    m, d, lock = build(hybrid, models, name)
    active = ",".join(f"{k}={v!r}" for k, v in ACTIVE.items())
    fk = json.loads(run([hybrid, "fk", "--active", active, "--json"]))
    place(m, d, lock, ACTIVE, fk["joint_solutions"][0], passive, OFF)
    t = settle(m, d)
    # the nearest closed-form solution (the start was 0.05 off branch 0's)
    def error(s):
        return max(abs(d.qpos[m.joint(j).qposadr[0]] - s[j]) for j in passive)
    errors = [error(s) for s in fk["joint_solutions"] if all(j in s for j in passive)]
    worst = min(errors)
    gap = closure(m, d)
    report = (f"{name}: settled in {t:.2f} s simulated; passive joints off the closed-form "
              f"forward solution by {worst:.1e} rad; loops closed to {gap:.1e} cm")
    ok = worst <= tolerance and gap <= tolerance
    if name == "hybrid":
        # the platform's pose against the nearest of the forward kinematics' poses, and the
        # settled joints against the inverse kinematics of the pose they reach
        end = m.site("end").id
        p, r = d.site_xpos[end], d.site_xmat[end].reshape(3, 3)
        def pose_gap(pose):
            t = np.array(pose["T"])
            return max(np.max(np.abs(t[:3, 3] - p)), np.max(np.abs(t[:3, :3] - r)) * 100.0)
        pose_error = min(pose_gap(pose) for pose in fk["poses"])
        pose = ",".join(repr(float(x)) for x in np.hstack([r, p[:, None]]).reshape(-1))
        ik = json.loads(run([hybrid, "ik", "--pose", pose, "--json"]))
        joints = {j: d.qpos[m.joint(j).qposadr[0]] for j in ["theta1", "theta2", "theta3", "theta4", "theta5", "L4"]}
        ik_error = min(max(abs(s[j] - joints[j]) for j in joints) for s in ik["solutions"])
        report += (f"; platform pose off the nearest forward pose by {pose_error:.1e} cm "
                   f"(rotation entries times 100 cm); joints off the inverse kinematics by {ik_error:.1e}")
        ok = ok and pose_error <= 1e-8 and ik_error <= 1e-8
    print(report)
    return ok


def trajectory(hybrid, models, tolerance):
    """The Section 5.3 trajectory: each sample's actives commanded in turn, the manipulator
    settling from the previous sample, its platform against the forward kinematics."""
    with tempfile.TemporaryDirectory() as tmp:
        run([hybrid, "trajectory", "--out", tmp])
        rows = list(csv.DictReader(open(f"{tmp}/trajectory.csv")))
    names = ["theta2", "L2", "L3", "L4", "L5", "L6"]
    samples = [{n: float(r[f"{n}_{'rad' if n == 'theta2' else 'cm'}"]) for n in names} for r in rows]
    lines = "\n".join(",".join(f"{n}={v!r}" for n, v in s.items()) for s in samples)
    fks = [json.loads(line) for line in subprocess.run(
        [hybrid, "fk", "--batch", "-", "--json"], input=lines, check=True,
        capture_output=True, text=True).stdout.splitlines()]
    m, d, lock = build(hybrid, models, "hybrid")
    passive = ["theta1", "theta3", "theta4", "theta5"]
    # start on the branch nearest the article's: the first forward solution
    place(m, d, lock, samples[0], fks[0]["joint_solutions"][0], passive, 0.0)
    end = m.site("end").id
    worst, slowest = 0.0, 0.0
    for sample, fk in zip(samples, fks):
        for a, k in lock.items():
            m.eq_data[k][0] = sample[a]
        slowest = max(slowest, settle(m, d, seconds=5.0))
        p, r = d.site_xpos[end], d.site_xmat[end].reshape(3, 3)
        gap = min(max(np.max(np.abs(np.array(q["T"])[:3, 3] - p)),
                      np.max(np.abs(np.array(q["T"])[:3, :3] - r)) * 100.0) for q in fk["poses"])
        worst = max(worst, gap)
    print(f"trajectory: {len(samples)} samples, each settled within {slowest:.2f} s simulated; "
          f"platform pose off the nearest forward pose by at most {worst:.1e} cm")
    return worst <= tolerance


def delta(hybrid, models, tolerance):
    """The Delta robot (`delta.dh`, limbs and rods): the shoulders locked, the platform started
    5 mm off the closed-form mode below the base, the rods' balls aimed at their platform
    anchors (the loops open by the offset); the settled platform against `hybrid delta`."""
    active = {"t1": 0.3, "t2": 0.5, "t3": 0.1}
    m, d, lock = build(hybrid, models, "delta", active)
    text = ",".join(f"{k}={v!r}" for k, v in active.items())
    modes = json.loads(run([hybrid, "delta", "--active", text, "--json"]))["modes"]
    below = min(modes, key=lambda q: q[2])
    for j, v in zip(["x", "y", "z"], below):
        d.qpos[m.joint(j).qposadr[0]] = v + 5.0
    for a, v in active.items():
        d.qpos[m.joint(a).qposadr[0]] = v
    aim_legs(m, d)
    t = settle(m, d)
    settled = [d.qpos[m.joint(j).qposadr[0]] for j in ["x", "y", "z"]]
    worst = max(abs(a - b) for a, b in zip(settled, below))
    gap = closure(m, d)
    print(f"delta: settled in {t:.2f} s simulated; platform off the closed-form forward "
          f"mode by {worst:.1e} mm; rods closed to {gap:.1e} mm")
    return worst <= tolerance and gap <= tolerance


def main():
    hybrid, models = sys.argv[1], sys.argv[2]
    ok = check(hybrid, models, "lower", ["theta1", "theta3"], 1e-9)
    ok &= check(hybrid, models, "hybrid", ["theta1", "theta3", "theta4", "theta5"], 1e-9)
    ok &= trajectory(hybrid, models, 1e-9)
    ok &= delta(hybrid, models, 1e-9)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()

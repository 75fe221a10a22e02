"""MuJoCo on the scene twirl's simulator benchmarks: how many physics steps a second.

The scene is twirl's 3D hold (`cargo bench --bench sim`, "3D"): a free hexagonal bar 40 mm
across flats and 100 mm long, 0.1 kg, no gravity; three planar fingers of links 60, 60 and
25 mm, every joint along the bar, bases 120 mm from the bar's axis at 272, 155 and 33
degrees (twirl-core's `PlanarHandLayout`); each finger's links are capsules of 5 mm radius
that collide with the bar, and its fingertip a capsule of r_f = 5 mm lying 20 mm along the
bar at the distal link's end (twirl's `fingertip_line_length_m`), so that each fingertip
makes a line contact on its face. The thumb (finger 0) is alone on the face at -y, fingers
1 and 2 share the face at +y 10.5 mm apart, each fingertip's distal link along its face's
normal; the fingers press into the bar (constant torques J^T F, eq 20: the thumb 2 N,
fingers 1 and 2 1 N each) over a light joint-space hold of the first posture (MuJoCo's
position servos, 2 N m/rad), which holds it (the bar moves 0.01 mm in 20 s). Friction 0.5
at every contact, as twirl's default mu; contacts stiffened to a 2 ms time constant
(MuJoCo's least at this step is two steps), the nearest to rapier's 300 Hz contacts. The 1
ms step, MuJoCo's default solver (Newton), and `multiccd` so that a capsule lying on a
face touches it along a line (several contact points, as rapier's manifolds do).

Run: `python3 tools/mujoco-compare/compare.py` (needs
`pip install -r tools/mujoco-compare/requirements.txt`). It prints the steps per second
over 20,000 steps (single thread, wall time), the mean number of contacts, and how far the
bar moved (the hold holds). BENCHMARKS.md sets the figures beside twirl's.
"""

import math
import time

import mujoco
import numpy as np

ACROSS_FLATS = 0.04
BAR_LENGTH = 0.1
BAR_MASS = 0.1
LINKS = (0.06, 0.06, 0.025)
R_F = 0.005
TIP_LENGTH = 0.02
BASE_RADIUS = 0.12
BASE_ANGLES_DEG = (272.0, 155.0, 33.0)
SPACING = 0.0105
# The thumb alone on its face balances fingers 1 and 2 together.
PUSH_N = (2.0, 1.0, 1.0)
HOLD_NM_PER_RAD = 2.0
HOLD_NMS_PER_RAD = 0.001
DT = 0.001
STEPS = 20_000


def hexagon_vertices():
    """The prism's 12 vertices: a hexagon with faces at -y and +y, +-L/2 along z."""
    circumradius = ACROSS_FLATS / math.sqrt(3.0)
    ring = [(circumradius * math.cos(math.radians(a)), circumradius * math.sin(math.radians(a)))
            for a in range(0, 360, 60)]
    return [(x, y, z) for z in (-BAR_LENGTH / 2, BAR_LENGTH / 2) for x, y in ring]


def finger_angles(base, tip, distal):
    """Joint angles (rad) of a planar finger whose fingertip point sits at `tip` with its
    distal link along `distal` (unit), the elbow bent the way that keeps it off the bar."""
    joint3 = (tip[0] - LINKS[2] * distal[0], tip[1] - LINKS[2] * distal[1])
    dx, dy = joint3[0] - base[0], joint3[1] - base[1]
    d = math.hypot(dx, dy)
    cos_q2 = (d * d - LINKS[0] ** 2 - LINKS[1] ** 2) / (2 * LINKS[0] * LINKS[1])
    best = None
    for sign in (1.0, -1.0):
        q2 = sign * math.acos(max(-1.0, min(1.0, cos_q2)))
        q1 = math.atan2(dy, dx) - math.atan2(LINKS[1] * math.sin(q2),
                                             LINKS[0] + LINKS[1] * math.cos(q2))
        q3 = math.atan2(distal[1], distal[0]) - q1 - q2
        elbow = (base[0] + LINKS[0] * math.cos(q1), base[1] + LINKS[0] * math.sin(q1))
        clearance = math.hypot(*elbow)
        if best is None or clearance > best[0]:
            best = (clearance, (q1, q2, q3))
    return best[1]


def scene_xml():
    half_flat = ACROSS_FLATS / 2
    # Tip centres: one fingertip radius off each face.
    contacts = [(0.0, -half_flat - R_F), (-SPACING / 2, half_flat + R_F),
                (SPACING / 2, half_flat + R_F)]
    normals = [(0.0, 1.0), (0.0, -1.0), (0.0, -1.0)]
    # A light joint-space hold of the first posture (MuJoCo's own position servos, so that
    # the loop stays in C): the pinch is neutral along its line without it.
    actuators = "".join(f'<position joint="f{f}j{j}" kp="{HOLD_NM_PER_RAD}" '
                        f'kv="{HOLD_NMS_PER_RAD}"/>' for f in range(3) for j in range(3))
    vertices = " ".join(f"{x:.6f} {y:.6f} {z:.6f}" for x, y, z in hexagon_vertices())
    fingers = []
    for f, angle in enumerate(BASE_ANGLES_DEG):
        base = (BASE_RADIUS * math.cos(math.radians(angle)),
                BASE_RADIUS * math.sin(math.radians(angle)))
        q = finger_angles(base, contacts[f], normals[f])
        links = []
        for j, (length, qj) in enumerate(zip(LINKS, q)):
            tip = (f'<geom name="tip{f}" type="capsule" size="{R_F} {TIP_LENGTH / 2}" '
                   f'pos="{length} 0 0" zaxis="0 0 1" contype="2" conaffinity="1"/>'
                   if j == 2 else "")
            links.append(
                f'<body name="f{f}l{j}" pos="{0 if j == 0 else LINKS[j - 1]} 0 0">'
                f'<joint name="f{f}j{j}" type="hinge" axis="0 0 1" ref="0" damping="0.001" '
                f'armature="0.00001"/>'
                f'<geom type="capsule" fromto="0 0 0 {length} 0 0" size="{R_F}" '
                f'mass="{(0.03, 0.02, 0.01)[j]}" contype="2" conaffinity="1"/>{tip}')
        body = "".join(links) + "</body>" * 3
        fingers.append((f'<body name="base{f}" pos="{base[0]} {base[1]} 0">{body}</body>', q))
    xml = f"""
<mujoco model="twirl hold">
  <option timestep="{DT}" gravity="0 0 0" integrator="implicitfast">
    <flag multiccd="enable"/>
  </option>
  <default><geom friction="0.5 0.005 0.0001" solref="0.002 1"/></default>
  <asset><mesh name="hexagon" vertex="{vertices}"/></asset>
  <worldbody>
    <body name="bar"><freejoint/>
      <geom type="mesh" mesh="hexagon" mass="{BAR_MASS}" contype="1" conaffinity="2"/>
    </body>
    {"".join(body for body, _ in fingers)}
  </worldbody>
  <actuator>{actuators}</actuator>
</mujoco>"""
    return xml, [q for _, q in fingers]


def main():
    xml, angles = scene_xml()
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    for f, q in enumerate(angles):
        for j in range(3):
            data.joint(f"f{f}j{j}").qpos[0] = q[j]
            data.ctrl[3 * f + j] = q[j]
    mujoco.mj_forward(model, data)
    # Each finger presses 1 N into the bar at its fingertip: tau = J^T F (eq 20).
    jacp = np.zeros((3, model.nv))
    for f in range(3):
        site = data.geom(f"tip{f}")
        mujoco.mj_jacGeom(model, data, jacp, None, site.id)
        inward = -np.sign(site.xpos[1])
        force = np.array([0.0, inward * PUSH_N[f], 0.0])
        tau = jacp.T @ force
        for j in range(3):
            joint = model.joint(f"f{f}j{j}")
            data.qfrc_applied[joint.dofadr[0]] = tau[joint.dofadr[0]]
    start = data.body("bar").xpos.copy()
    contacts = 0
    began = time.perf_counter()
    for _ in range(STEPS):
        mujoco.mj_step(model, data)
        contacts += data.ncon
    seconds = time.perf_counter() - began
    moved = np.linalg.norm(data.body("bar").xpos - start)
    print(f"mujoco {mujoco.__version__}: {STEPS / seconds:,.0f} steps/s "
          f"({seconds / STEPS * 1e6:.1f} us a step), {contacts / STEPS:.1f} contacts a step, "
          f"the bar moved {moved * 1e3:.2f} mm in {STEPS * DT:.0f} s")


if __name__ == "__main__":
    main()

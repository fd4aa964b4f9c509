"""Writes the URDF test models of limbkin from published dimensions.

Run from the repository root: ``python tests/models/generate.py``. The files are committed;
this script documents where every number comes from.
"""

import math

HALF_PI = repr(math.pi / 2)
NEG_HALF_PI = repr(-math.pi / 2)
TWO_PI = 2 * math.pi


def inertial(mass, com, ixx, iyy, izz):
    return (
        "    <inertial>\n"
        f'      <origin xyz="{com}" rpy="0 0 0"/>\n'
        f'      <mass value="{mass}"/>\n'
        f'      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>\n'
        "    </inertial>"
    )


def link(name, *inert):
    if not inert:
        return f'  <link name="{name}"/>\n'
    return f'  <link name="{name}">\n{inertial(*inert)}\n  </link>\n'


def joint(name, kind, parent, child, xyz, rpy="0 0 0", axis=None, limit=None, dynamics=None):
    s = (
        f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
        f'    <child link="{child}"/>\n    <origin xyz="{xyz}" rpy="{rpy}"/>\n'
    )
    if axis:
        s += f'    <axis xyz="{axis}"/>\n'
    if limit:
        lo, hi, effort, velocity = limit
        s += f'    <limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="{velocity}"/>\n'
    if dynamics:
        s += f'    <dynamics damping="{dynamics[0]}" friction="{dynamics[1]}"/>\n'
    return s + "  </joint>\n"


def ur5():
    """UR5: Universal Robots' published kinematics (d1 = 0.089159, a2 = 0.425, a3 = 0.39225,
    d4 = 0.10915 = 0.13585 - 0.1197 + 0.093, d5 = 0.09465, d6 = 0.0823), laid out as in
    ur_description, with its cylinder-approximated inertias."""
    big, small = (-TWO_PI, TWO_PI, 150, 3.15), (-TWO_PI, TWO_PI, 28, 3.2)
    u = '<?xml version="1.0"?>\n<!-- UR5 from published dimensions (tests/models/generate.py) -->\n<robot name="ur5">\n'
    u += link("world")
    u += joint("world_joint", "fixed", "world", "base_link", "0 0 0")
    u += link("base_link", 4.0, "0 0 0", 0.00443333156, 0.00443333156, 0.0072)
    u += joint("shoulder_pan_joint", "revolute", "base_link", "shoulder_link", "0 0 0.089159", "0 0 0", "0 0 1", big, (0.1, 0.0))
    u += link("shoulder_link", 3.7, "0 0 0", 0.010267495893, 0.010267495893, 0.00666)
    u += joint("shoulder_lift_joint", "revolute", "shoulder_link", "upper_arm_link", "0 0.13585 0", f"0 {HALF_PI} 0", "0 1 0", big, (0.1, 0.0))
    u += link("upper_arm_link", 8.393, "0 0 0.28", 0.22689067591, 0.22689067591, 0.0151074)
    u += joint("elbow_joint", "revolute", "upper_arm_link", "forearm_link", "0 -0.1197 0.425", "0 0 0", "0 1 0", (-math.pi, math.pi, 150, 3.15), (0.1, 0.0))
    u += link("forearm_link", 2.275, "0 0 0.25", 0.049443313556, 0.049443313556, 0.004095)
    u += joint("wrist_1_joint", "revolute", "forearm_link", "wrist_1_link", "0 0 0.39225", f"0 {HALF_PI} 0", "0 1 0", small)
    u += link("wrist_1_link", 1.219, "0 0 0", 0.111172755531, 0.111172755531, 0.21942)
    u += joint("wrist_2_joint", "revolute", "wrist_1_link", "wrist_2_link", "0 0.093 0", "0 0 0", "0 0 1", small)
    u += link("wrist_2_link", 1.219, "0 0 0", 0.111172755531, 0.111172755531, 0.21942)
    u += joint("wrist_3_joint", "revolute", "wrist_2_link", "wrist_3_link", "0 0 0.09465", "0 0 0", "0 1 0", small)
    u += link("wrist_3_link", 0.1879, "0 0 0", 0.0171364731454, 0.0171364731454, 0.033822)
    u += joint("ee_fixed_joint", "fixed", "wrist_3_link", "ee_link", "0 0.0823 0", f"0 0 {HALF_PI}")
    u += link("ee_link", 0.001, "-0.01 0 0", 1e-6, 1e-6, 1e-6)
    u += joint("tool0_joint", "fixed", "wrist_3_link", "tool0", "0 0.0823 0", f"{NEG_HALF_PI} 0 0")
    u += link("tool0")
    return u + "</robot>\n"


def panda():
    """Panda arm: Franka Emika's published modified-DH parameters (a, d, alpha), flange at
    0.107 m, hand turned by -pi/4, fingers on prismatic joints; link masses and centres of
    mass from Gaz et al., IEEE RA-L 2019 (rounded), diagonal inertias."""
    limits = [(-2.8973, 2.8973, 87, 2.175), (-1.7628, 1.7628, 87, 2.175), (-2.8973, 2.8973, 87, 2.175),
              (-3.0718, -0.0698, 87, 2.175), (-2.8973, 2.8973, 12, 2.61), (-0.0175, 3.7525, 12, 2.61),
              (-2.8973, 2.8973, 12, 2.61)]
    origins = [("0 0 0.333", "0 0 0"), ("0 0 0", f"{NEG_HALF_PI} 0 0"), ("0 -0.316 0", f"{HALF_PI} 0 0"),
               ("0.0825 0 0", f"{HALF_PI} 0 0"), ("-0.0825 0.384 0", f"{NEG_HALF_PI} 0 0"),
               ("0 0 0", f"{HALF_PI} 0 0"), ("0.088 0 0", f"{HALF_PI} 0 0")]
    inertias = [(4.970684, "0.003875 0.002081 -0.04762", 0.70337, 0.70661, 0.0091170),
                (0.646926, "-0.003141 -0.02872 0.003495", 0.0079620, 0.028110, 0.025995),
                (3.228604, "0.027518 0.039252 -0.066502", 0.037242, 0.036155, 0.010830),
                (3.587895, "-0.05317 0.104419 0.027454", 0.025853, 0.019552, 0.028323),
                (1.225946, "-0.011953 0.041065 -0.038437", 0.035549, 0.029474, 0.008627),
                (1.666555, "0.060149 -0.014117 -0.010517", 0.001964, 0.004354, 0.005433),
                (0.735522, "0.010517 -0.004252 0.061597", 0.012516, 0.010027, 0.004815)]
    p = '<?xml version="1.0"?>\n<!-- Panda arm from published DH parameters (tests/models/generate.py) -->\n<robot name="panda">\n'
    p += link("panda_link0", 0.629769, "-0.041018 -0.00014 0.049974", 0.00315, 0.00388, 0.004285)
    for i in range(7):
        p += joint(f"panda_joint{i + 1}", "revolute", f"panda_link{i}", f"panda_link{i + 1}", *origins[i], "0 0 1", limits[i])
        p += link(f"panda_link{i + 1}", *inertias[i])
    p += joint("panda_joint8", "fixed", "panda_link7", "panda_link8", "0 0 0.107")
    p += link("panda_link8")
    p += joint("panda_hand_joint", "fixed", "panda_link8", "panda_hand", "0 0 0", f"0 0 {repr(-math.pi / 4)}")
    p += link("panda_hand", 0.73, "0 0.0015244 0.0275912", 0.00278560230025, 0.000400033405336, 0.00256378041832)
    for k, (side, y) in enumerate((("left", 1), ("right", -1))):
        p += joint(f"panda_finger_joint{k + 1}", "prismatic", "panda_hand", f"panda_{side}finger", "0 0 0.0584", "0 0 0", f"0 {y} 0", (0.0, 0.04, 20, 0.2))
        p += link(f"panda_{side}finger", 0.015, f"0 {0.0145 * y} 0.022", 2.375e-06, 2.375e-06, 7.5e-07)
    return p + "</robot>\n"


if __name__ == "__main__":
    for name, text in (("ur5", ur5()), ("panda", panda())):
        with open(f"tests/models/{name}.urdf", "w") as f:
            f.write(text)

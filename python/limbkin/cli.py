"""The ``limbkin`` command: ``demo`` (the lecture's worked examples), ``robots``, ``info``."""

from __future__ import annotations

import argparse
import sys
from typing import List, Optional

import numpy as np

from limbkin import robots
from limbkin._limbkin import Robot


def _info(robot: Robot) -> str:
    lines = [repr(robot), f"  frames: {', '.join(robot.frame_names)}"]
    for name, kind, lo, hi in zip(robot.joint_names, robot.joint_types, robot.lower_limits, robot.upper_limits):
        lines.append(f"  {name:<24} {kind:<11} [{lo:+.4g}, {hi:+.4g}]")
    lines.append(f"  total mass {robot.total_mass:.4g} kg")
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="limbkin", description="Kinematics and dynamics of serial limbs.")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("demo", help="run the lecture's worked examples on built-in models")
    sub.add_parser("robots", help="list the built-in models")
    info = sub.add_parser("info", help="describe a built-in model or a URDF chain")
    info.add_argument("model", help="a built-in name (see `limbkin robots`) or a URDF path")
    info.add_argument("--base", default=None)
    info.add_argument("--tip", default=None)
    args = parser.parse_args(argv)

    np.set_printoptions(precision=4, suppress=True, floatmode="maxprec")
    if args.command == "demo":
        from limbkin.demo import run

        run(sys.stdout)
    elif args.command == "robots":
        for name, make in robots.BUILT_IN.items():
            print(f"{name:<10} {(make.__doc__ or '').strip().splitlines()[0]}")
    elif args.command == "info":
        if args.model in robots.BUILT_IN:
            robot = robots.BUILT_IN[args.model]()
        else:
            robot = Robot.from_urdf(args.model, base=args.base, tip=args.tip)
        print(_info(robot))
    return 0

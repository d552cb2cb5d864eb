"""Render the hrp2box robot standing (MuJoCo, headless) to ``robots/hrp2box/hrp2box.png``.

    MUJOCO_GL=egl python tools/render_hrp2box.py [--out PATH]

The right arm is raised forward with its hand closed at the ``success`` reference, to show
the hand frame convention (with the arm pointing forward the hand frame is the world frame).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import mujoco
import numpy as np

from csgc.robots import load_robot
from csgc.sim.robot import build_robot_only_model, set_initial_posture

OUTPUT = Path(__file__).resolve().parent.parent / "robots" / "hrp2box" / "hrp2box.png"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUTPUT)
    args = parser.parse_args()
    desc = load_robot("hrp2box")
    model, handles = build_robot_only_model(desc)
    data = mujoco.MjData(model)
    q = np.array(desc.standing_q())
    q[desc.joint_names.index("right_shoulder_pitch")] = -1.4
    q[desc.joint_names.index("right_elbow")] = -0.2
    set_initial_posture(model, data, handles, q)
    data.qpos[handles.hand_qpos_adr["right_hand"]] = desc.grasp_references["right_hand"]["success"]
    mujoco.mj_forward(model, data)
    renderer = mujoco.Renderer(model, 480, 480)
    camera = mujoco.MjvCamera()
    camera.lookat[:] = [0.1, 0.0, 0.75]
    camera.distance = 2.4
    camera.azimuth = -150
    camera.elevation = -12
    renderer.update_scene(data, camera)
    plt.imsave(args.out, renderer.render())
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

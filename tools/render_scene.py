"""Render a task file's world at its start, seen from above, as a PNG.

Usage: python tools/render_scene.py TASK_FILE -o OUT.png [--width 1000] [--height 600]

Builds the MuJoCo world the runner would build (robot at the origin, objects at their
task-file poses, room walls) and renders it off-screen (``MUJOCO_GL=egl`` by default;
``osmesa`` also works). The camera looks at the room's centre from its -y side, tilted
down 58 deg, so +x runs to the right. Used for the README's picture of the paper room.
"""

from __future__ import annotations

import argparse
import os
import sys


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--width", type=int, default=1000)
    ap.add_argument("--height", type=int, default=600)
    args = ap.parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    import matplotlib.pyplot as plt
    import mujoco

    from csgc.compiler import CompileContext, load_checked
    from csgc.robots import load_robot
    from csgc.sim.world import build_world

    loaded = load_checked(args.file, (), CompileContext.default())
    model = loaded.model
    world = build_world(model.objects, load_robot(model.robot), room=model.room)
    mujoco.mj_forward(world.model, world.data)
    vis = world.model.vis
    vis.global_.offwidth, vis.global_.offheight = max(args.width, 640), max(args.height, 480)
    vis.headlight.ambient[:] = [0.45, 0.45, 0.45]
    vis.headlight.diffuse[:] = [0.5, 0.5, 0.5]
    cam = mujoco.MjvCamera()
    if model.room is not None:
        (x0, y0), (x1, y1) = model.room.min_xy_m, model.room.max_xy_m
        cam.lookat[:] = [(x0 + x1) / 2, (y0 + y1) / 2, 0.3]
        cam.distance = 1.0 * max(x1 - x0, y1 - y0)
    else:
        cam.lookat[:] = [1.0, 0.0, 0.5]
        cam.distance = 4.0
    cam.azimuth, cam.elevation = 90.0, -58.0
    renderer = mujoco.Renderer(world.model, args.height, args.width)
    renderer.update_scene(world.data, cam)
    plt.imsave(args.out, renderer.render())
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

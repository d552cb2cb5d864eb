"""Frames of a recorded run side by side in one PNG (the README's strip).

Usage: python tools/render_strip.py RUN_DIR -o OUT.png --times 14.3 29 50 76
       [--frame-width 640] [--shadows]

Each frame is what ``csgc render`` draws at that sim time (s) at 1280x720 (the follow
camera is run for the 3 s before it), scaled to ``--frame-width`` px and put in a row
with 8 px white gaps. ``--shadows`` turns on MuJoCo's shadows and multisampling (slower;
fine for a few stills). Off-screen through ``MUJOCO_GL`` (egl by default).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--times", type=float, nargs="+", required=True)
    ap.add_argument("--frame-width", type=int, default=640)
    ap.add_argument("--shadows", action="store_true")
    args = ap.parse_args(argv)
    from PIL import Image

    from csgc.video.render import render_stills

    stills = render_stills(args.run_dir, sorted(args.times), shadows=args.shadows)
    w = args.frame_width
    h = round(w * stills[0].shape[0] / stills[0].shape[1])
    gap = 8
    strip = Image.new("RGB", (len(stills) * w + (len(stills) - 1) * gap, h), "white")
    for i, rgb in enumerate(stills):
        strip.paste(Image.fromarray(np.asarray(rgb)).resize((w, h), Image.LANCZOS),
                    (i * (w + gap), 0))
    strip.save(args.out, optimize=True)
    print(f"wrote {args.out} ({strip.width}x{strip.height})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Regenerate docs/images/pipeline.png, the README's picture of what t2a does.

Run from the repository root: ``python docs/images/make_pipeline_picture.py``.
"""

from __future__ import annotations

import io
from pathlib import Path

from PIL import Image, ImageDraw, ImageFont

import t2a

HERE = Path(__file__).resolve().parent
SIZE = 360


def main() -> None:
    design = t2a.Design.from_prompt("Make me a chair", check_robot=False, image_size=SIZE)
    assert design.images is not None and design.plan is not None
    steps = [
        (design.images.view, "1. mesh from the prompt"),
        (design.images.labels[0], "2. cubes and numbered faces"),
        (t2a.render_assembly(design.plan, size=SIZE), "3. panels on seat + backrest"),
    ]
    pad, caption = 16, 34
    canvas = Image.new("RGB", (len(steps) * (SIZE + pad) + pad, SIZE + caption + 2 * pad), "white")
    draw = ImageDraw.Draw(canvas)
    font = ImageFont.load_default(size=20)
    for i, (png, text) in enumerate(steps):
        x = pad + i * (SIZE + pad)
        canvas.paste(Image.open(io.BytesIO(png)).convert("RGB"), (x, pad))
        draw.text((x + SIZE // 2, pad + SIZE + 8), text, fill="black", font=font, anchor="mt")
    draw.text((pad, 4), '"Make me a chair"', fill="#555555", font=ImageFont.load_default(size=16))
    canvas.save(HERE / "pipeline.png", optimize=True)


if __name__ == "__main__":
    main()

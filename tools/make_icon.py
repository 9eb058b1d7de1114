"""Draws the studio's icon, a waving figure over three timeline tracks, as both
packaging/icons/studio.svg and a 256×256 RGBA packaging/icons/studio-256.png.

One list of shapes is written as SVG and rasterised here with numpy (signed distances,
4×4 supersampling), so the two files show the same picture without an SVG renderer.

    .venv/bin/python tools/make_icon.py
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

SIZE_PX = 256
SUPERSAMPLE = 4
ICONS = Path(__file__).resolve().parents[1] / "packaging" / "icons"
Float = NDArray[np.float64]


@dataclass(frozen=True)
class RoundedRect:
    x: float
    y: float
    w: float
    h: float
    r: float
    color: str

    def svg(self) -> str:
        return (
            f'<rect x="{self.x:g}" y="{self.y:g}" width="{self.w:g}" height="{self.h:g}"'
            f' rx="{self.r:g}" fill="{self.color}"/>'
        )

    def distance(self, px: Float, py: Float) -> Float:
        cx, cy = self.x + self.w / 2, self.y + self.h / 2
        qx = np.abs(px - cx) - (self.w / 2 - self.r)
        qy = np.abs(py - cy) - (self.h / 2 - self.r)
        outside = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0))
        return outside + np.minimum(np.maximum(qx, qy), 0) - self.r


@dataclass(frozen=True)
class Circle:
    cx: float
    cy: float
    r: float
    color: str

    def svg(self) -> str:
        return f'<circle cx="{self.cx:g}" cy="{self.cy:g}" r="{self.r:g}" fill="{self.color}"/>'

    def distance(self, px: Float, py: Float) -> Float:
        return np.hypot(px - self.cx, py - self.cy) - self.r


@dataclass(frozen=True)
class Stroke:
    """A polyline of round-capped, round-joined segments."""

    points: tuple[tuple[float, float], ...]
    width: float
    color: str

    def svg(self) -> str:
        pts = " ".join(f"{x:g},{y:g}" for x, y in self.points)
        return (
            f'<polyline points="{pts}" fill="none" stroke="{self.color}"'
            f' stroke-width="{self.width:g}" stroke-linecap="round" stroke-linejoin="round"/>'
        )

    def distance(self, px: Float, py: Float) -> Float:
        best = np.full(px.shape, np.inf)
        for (ax, ay), (bx, by) in zip(self.points, self.points[1:], strict=False):
            dx, dy = bx - ax, by - ay
            t = np.clip(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
            best = np.minimum(best, np.hypot(px - ax - t * dx, py - ay - t * dy))
        return best - self.width / 2


Shape = RoundedRect | Circle | Stroke

BODY = "#fff4e0"
SHAPES: tuple[Shape, ...] = (
    RoundedRect(8, 8, 240, 240, 44, "#1f3a5f"),
    # Three tracks of the timeline: body, speech, camera, each with a clip.
    RoundedRect(28, 176, 200, 14, 7, "#2e4f7a"),
    RoundedRect(40, 176, 120, 14, 7, "#f2a541"),
    RoundedRect(28, 198, 200, 14, 7, "#2e4f7a"),
    RoundedRect(92, 198, 100, 14, 7, "#5cc8a1"),
    RoundedRect(28, 220, 200, 14, 7, "#2e4f7a"),
    RoundedRect(60, 220, 150, 14, 7, "#e85d75"),
    # The figure, waving with its right hand (on the viewer's left).
    Circle(128, 48, 17, BODY),
    Stroke(((128, 70), (128, 118)), 14, BODY),  # spine
    Stroke(((104, 160), (116, 136), (128, 118), (140, 136), (152, 160)), 12, BODY),  # legs
    Stroke(((128, 82), (152, 100), (164, 122)), 11, BODY),  # left arm, down
    Stroke(((128, 82), (100, 72), (86, 40)), 11, BODY),  # right arm, raised
    Stroke(((76, 30), (72, 22)), 5, "#f2a541"),  # motion lines of the wave
    Stroke(((92, 24), (94, 15)), 5, "#f2a541"),
)


def svg() -> str:
    body = "\n  ".join(s.svg() for s in SHAPES)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{SIZE_PX}" height="{SIZE_PX}"'
        f' viewBox="0 0 {SIZE_PX} {SIZE_PX}">\n  <title>VH Studio</title>\n  {body}\n</svg>\n'
    )


def _rgb(color: str) -> Float:
    return np.array([int(color[i : i + 2], 16) for i in (1, 3, 5)], np.float64) / 255.0


def raster(size_px: int = SIZE_PX) -> NDArray[np.uint8]:
    """The (size, size, 4) RGBA pixels: shapes painted in order, "over", straight alpha."""
    n = size_px * SUPERSAMPLE
    centres = (np.arange(n) + 0.5) * (SIZE_PX / n)
    px, py = np.meshgrid(centres, centres)
    premul = np.zeros((n, n, 4))
    for shape in SHAPES:
        cover = (shape.distance(px, py) <= 0).astype(np.float64)[..., None]
        paint = np.append(_rgb(shape.color), 1.0)
        premul = paint * cover + premul * (1 - cover)
    premul = premul.reshape(size_px, SUPERSAMPLE, size_px, SUPERSAMPLE, 4).mean(axis=(1, 3))
    alpha = premul[..., 3:]
    rgb = np.divide(premul[..., :3], alpha, out=np.zeros_like(premul[..., :3]), where=alpha > 0)
    rgba = np.concatenate([rgb, alpha], axis=-1)
    return np.round(rgba * 255).astype(np.uint8)


def encode_rgba_png(image: NDArray[np.uint8]) -> bytes:
    """PNG bytes of an (H, W, 4) uint8 image (the studio's writer, studio/preview/png.py, is RGB)."""
    h, w, _ = image.shape
    rows = np.concatenate([np.zeros((h, 1), np.uint8), image.reshape(h, w * 4)], axis=1)

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(rows.tobytes(), 9))
        + chunk(b"IEND", b"")
    )


def main() -> None:
    ICONS.mkdir(parents=True, exist_ok=True)
    (ICONS / "studio.svg").write_text(svg(), encoding="utf-8")
    (ICONS / f"studio-{SIZE_PX}.png").write_bytes(encode_rgba_png(raster()))
    print(f"wrote {ICONS / 'studio.svg'} and {ICONS / f'studio-{SIZE_PX}.png'}")


if __name__ == "__main__":
    main()

"""Small drawing helpers: colours, rigid transforms, meshcat geometry the
package needs (a plane, a line strip) and a rendered text label."""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from ._meshcat import mg

__all__ = [
    "EPS",
    "Plane",
    "frame_with_y",
    "hex_color",
    "interp",
    "label_png",
    "line",
    "pose",
    "translation",
    "unit",
]

EPS = 1e-12
"""Vectors shorter than this [m or N] have no direction."""
LEGEND_TEXT = (40, 40, 40)
"""RGB 0-255 of label text."""


def hex_color(rgb: tuple[float, float, float]) -> int:
    """An RGB triple (0..1) as meshcat's 0xRRGGBB integer."""
    r, g, b = (round(255 * c) for c in rgb)
    return (r << 16) | (g << 8) | b


def unit(v: np.ndarray) -> np.ndarray | None:
    """``v / |v|``, or ``None`` when ``v`` is (nearly) zero."""
    n = float(np.linalg.norm(v))
    return v / n if n > EPS else None


def interp(t_new: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear interpolation of the columns of ``y`` (N, k) at ``t_new``."""
    if len(t) == 1:
        return np.repeat(y[:1], len(t_new), axis=0)
    return np.column_stack([np.interp(t_new, t, y[:, j]) for j in range(y.shape[1])])


def translation(p: np.ndarray) -> np.ndarray:
    """The 4x4 transform that moves by ``p``."""
    T = np.eye(4)
    T[:3, 3] = p
    return T


def pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The 4x4 transform of rotation ``R`` and translation ``p``."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def frame_with_y(u: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """A rotation whose y column is ``u`` (meshcat cylinders lie along y)."""
    a = unit(np.cross(u, normal))
    if a is None:
        a = unit(np.cross(u, [1.0, 0.0, 0.0]))
        if a is None:
            a = unit(np.cross(u, [0.0, 1.0, 0.0]))
    assert a is not None
    return np.column_stack([a, u, np.cross(a, u)])


class Plane(mg.Geometry):
    """three.js ``PlaneGeometry`` (``width`` along x, ``height`` along y, facing +z);
    meshcat 0.3.2 has no class for it."""

    def __init__(self, width: float, height: float) -> None:
        super().__init__()
        self.width = width
        self.height = height

    def lower(self, object_data: Any) -> dict[str, Any]:
        return {
            "uuid": self.uuid,
            "type": "PlaneGeometry",
            "width": self.width,
            "height": self.height,
        }


def line(points: np.ndarray, rgb: tuple[float, float, float]) -> mg.Line:
    """A line strip through ``points`` (k, 3)."""
    return mg.Line(
        mg.PointsGeometry(np.ascontiguousarray(points.T, dtype=np.float32)),
        mg.LineBasicMaterial(color=hex_color(rgb)),
    )


def label_png(text: str, px: int = 64) -> tuple[bytes, float]:
    """``text`` rendered dark on transparent, as PNG bytes, and its width/height ratio."""
    from PIL import Image, ImageDraw, ImageFont  # lazy: only the legend needs Pillow

    try:
        font: Any = ImageFont.load_default(size=px)
    except (TypeError, OSError):  # pragma: no cover - Pillow without FreeType
        font = ImageFont.load_default()
    left, top, right, bottom = font.getbbox(text)
    pad = px // 4
    width, height = int(right - left) + 2 * pad, int(bottom - top) + 2 * pad
    image = Image.new("RGBA", (width, height), (255, 255, 255, 0))
    ImageDraw.Draw(image).text((pad - left, pad - top), text, font=font, fill=(*LEGEND_TEXT, 255))
    out = io.BytesIO()
    image.save(out, format="PNG")
    return out.getvalue(), width / height

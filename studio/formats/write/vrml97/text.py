"""Low-level VRML97 text: numbers as the file prints them, the two-space indenting Writer, shapes
with DEF/USE appearances, and interpolators keyed on the master clock with their ROUTEs.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from studio.engine import quaternion as quat
from studio.formats.world import looks
from studio.formats.world.looks import Part
from studio.formats.world.records import Curve, Float


def num(values: Float | tuple[float, ...] | list[float]) -> str:
    """Numbers as the file prints them: four decimals, no trailing zeros."""
    return " ".join(_short(v) for v in np.asarray(values, np.float64).ravel().tolist())


def _short(v: float) -> str:
    text = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def rows(values: Float) -> Iterator[str]:
    """One line per key: rows of an (K, n) array, fast (the files are mostly these)."""
    flat = np.round(np.asarray(values, np.float64), 4) + 0.0
    pattern = " ".join(["%.4f"] * flat.shape[1]) + ","
    for row in flat.tolist():
        yield pattern % tuple(row)


def rotation_text(q: Float) -> str:
    return num(quat.to_axis_angle(q))


def quoted(text: str) -> str:
    """`text` escaped for the inside of a VRML string."""
    return text.replace("\\", "\\\\").replace('"', '\\"')


def one_line(text: str) -> str:
    """`text` with its runs of white space (newlines too) made single spaces, for a comment."""
    return " ".join(text.split())


class Writer:
    """Lines of a VRML97 file with two-space indentation."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.depth = 0
        self.defined: set[str] = set()

    def line(self, text: str) -> None:
        self.lines.append("  " * self.depth + text)

    def open(self, text: str) -> None:
        self.line(text)
        self.depth += 1

    def close(self, text: str = "}") -> None:
        self.depth -= 1
        self.line(text)

    def block(self, text: str, values: Iterator[str]) -> None:
        """A multi-valued field, one value (a key) per line."""
        self.open(f"{text} [")
        pad = "  " * self.depth
        self.lines.extend(pad + v for v in values)
        self.close("]")


def write_shape(
    w: Writer, part: Part, appearance: str, color: tuple[float, float, float] | None = None
) -> None:
    """A Transform holding the part's Shape, with the named appearance (in `color`, if given)."""
    w.open("Transform {")
    w.line(f"translation {num(part.center)}")
    if part.rotation[3] != 0.0:
        w.line(f"rotation {num(part.rotation)}")
    if part.shape == "ellipsoid":
        w.line(f"scale {num(part.size)}")
    w.open("children Shape {")
    write_appearance(w, appearance, color)
    if part.shape == "cylinder":
        w.line(f"geometry Cylinder {{ radius {num(part.size[:1])} height {num(part.size[1:])} }}")
    elif part.shape == "box":
        w.line(f"geometry Box {{ size {num(part.size)} }}")
    else:
        r = 1.0 if part.shape == "ellipsoid" else part.size[0]
        w.line(f"geometry Sphere {{ radius {num([r])} }}")
    w.close()
    w.close()


def write_appearance(w: Writer, name: str, color: tuple[float, float, float] | None = None) -> None:
    """DEF the appearance on its first use (in `color`, skin where none is given, as
    studio.formats.world.looks.material says a viewer shows it), USE it after."""
    if name in w.defined:
        w.line(f"appearance USE {name}")
        return
    w.defined.add(name)
    fields = " ".join(f"{k} {num(v)}" for k, v in looks.material(color or looks.SKIN).items())
    w.line(f"appearance DEF {name} Appearance {{ material Material {{ {fields} }} }}")


def write_interpolator(
    w: Writer, kind: str, name: str, curve: Curve, duration_s: float, routes: list[str], target: str
) -> None:
    """An interpolator of `curve` on the master clock, routed to `target` (NODE.set_field)."""
    w.open(f"DEF {name} {kind}Interpolator {{")
    w.block("key", (f"{t / duration_s:.5f}," for t in curve.times.tolist()))
    values = curve.values
    if kind == "Orientation":
        values = quat.to_axis_angle(values)
    w.block("keyValue", rows(values))
    w.close()
    routes.append(f"ROUTE Clock.fraction_changed TO {name}.set_fraction")
    routes.append(f"ROUTE {name}.value_changed TO {target}")


def write_scalar(
    w: Writer, name: str, curve: Curve, d: float, routes: list[str], target: str
) -> None:
    """A ScalarInterpolator of a one-value `curve` on the master clock, routed to `target`."""
    w.open(f"DEF {name} ScalarInterpolator {{")
    w.block("key", (f"{t / d:.5f}," for t in curve.times.tolist()))
    w.block("keyValue", rows(curve.values))
    w.close()
    routes.append(f"ROUTE Clock.fraction_changed TO {name}.set_fraction")
    routes.append(f"ROUTE {name}.value_changed TO {target}")

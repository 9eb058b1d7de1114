"""Writes a sampled world (studio.formats.vrml_export) as a readable VRML97 file.

Each character is an H-Anim 1.1 Humanoid whose Humanoid/Joint/Segment/Site/Displacer PROTOs are
declared at the top of the file; DEF names come from the H-Anim names (`hanim_l_knee`), nodes
are indented by two spaces and there is one ROUTE per line. The body parts drawn are sized from
the skeleton (`body_parts`, shared with the X3D export).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio import __version__
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.props import Primitive
from studio.formats.vrml_export import Curve, HumanoidWorld, PropWorld, World, def_name

Float = NDArray[np.float64]
SKY_COLOR = (0.2, 0.3, 0.5)
"""The plain background, so a figure's pixels are easy to find."""
SKIN = (0.85, 0.62, 0.48)
PROP_COLOR = (0.55, 0.5, 0.45)
BONE_RADIUS_M = {
    "pelvis": 0.09, "spine": 0.1, "neck": 0.05, "head": 0.05, "left_arm": 0.045,
    "right_arm": 0.045, "left_leg": 0.065, "right_leg": 0.065, "left_hand": 0.01,
    "right_hand": 0.01,
}  # fmt: skip
"""A bone's radius, by the region of the joint it leads to."""
SEGMENT_NAMES = {
    "HumanoidRoot": "sacrum", "sacroiliac": "pelvis", "vl5": "l5", "skullbase": "skull",
    **{f"{s}_{j}": f"{s}_{g}" for s in "lr" for j, g in (
        ("hip", "thigh"), ("knee", "calf"), ("ankle", "hindfoot"), ("midtarsal", "middistal"),
        ("shoulder", "upperarm"), ("elbow", "forearm"), ("wrist", "hand"))},
}  # fmt: skip
"""H-Anim 1.1's segment names for the LOA1 joints; other joints' segments are JOINT_segment."""
HAND_SITES = ("l_metacarpal_pha2_pt", "r_metacarpal_pha2_pt", "skull_tip")

PROTOS = """\
# H-Anim 1.1 node types, declared here so any VRML97 browser can read the humanoids.
PROTO Joint [
  exposedField SFVec3f center 0 0 0
  exposedField MFNode children []
  exposedField MFFloat llimit []
  exposedField SFRotation limitOrientation 0 0 1 0
  exposedField SFString name ""
  exposedField SFRotation rotation 0 0 1 0
  exposedField SFVec3f scale 1 1 1
  exposedField SFRotation scaleOrientation 0 0 1 0
  exposedField MFFloat stiffness [0 0 0]
  exposedField SFVec3f translation 0 0 0
  exposedField MFFloat ulimit []
  exposedField MFInt32 skinCoordIndex []
  exposedField MFFloat skinCoordWeight []
  eventIn MFNode addChildren
  eventIn MFNode removeChildren
] {
  Transform {
    center IS center
    children IS children
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    translation IS translation
    addChildren IS addChildren
    removeChildren IS removeChildren
  }
}
PROTO Segment [
  field SFVec3f bboxCenter 0 0 0
  field SFVec3f bboxSize -1 -1 -1
  exposedField SFVec3f centerOfMass 0 0 0
  exposedField MFNode children []
  exposedField SFNode coord NULL
  exposedField MFNode displacers []
  exposedField SFFloat mass 0
  exposedField MFFloat momentsOfInertia [0 0 0 0 0 0 0 0 0]
  exposedField SFString name ""
  eventIn MFNode addChildren
  eventIn MFNode removeChildren
] {
  Group {
    children IS children
    addChildren IS addChildren
    removeChildren IS removeChildren
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
  }
}
PROTO Site [
  exposedField MFNode children []
  exposedField SFString name ""
  exposedField SFVec3f translation 0 0 0
  exposedField SFRotation rotation 0 0 1 0
  exposedField SFVec3f center 0 0 0
  exposedField SFVec3f scale 1 1 1
  exposedField SFRotation scaleOrientation 0 0 1 0
  eventIn MFNode addChildren
  eventIn MFNode removeChildren
] {
  Transform {
    children IS children
    translation IS translation
    rotation IS rotation
    center IS center
    scale IS scale
    scaleOrientation IS scaleOrientation
    addChildren IS addChildren
    removeChildren IS removeChildren
  }
}
PROTO Displacer [
  exposedField MFInt32 coordIndex []
  exposedField MFVec3f displacements []
  exposedField SFString name ""
] {
  WorldInfo { }
}
PROTO Humanoid [
  field SFVec3f bboxCenter 0 0 0
  field SFVec3f bboxSize -1 -1 -1
  exposedField SFVec3f center 0 0 0
  exposedField MFString info []
  exposedField MFNode joints []
  exposedField SFString name ""
  exposedField SFRotation rotation 0 0 1 0
  exposedField SFVec3f scale 1 1 1
  exposedField SFRotation scaleOrientation 0 0 1 0
  exposedField MFNode segments []
  exposedField MFNode sites []
  exposedField MFNode skeleton []
  exposedField MFNode skin []
  exposedField SFNode skinCoord NULL
  exposedField SFNode skinNormal NULL
  exposedField SFVec3f translation 0 0 0
  exposedField SFString version "1.1"
  exposedField MFNode viewpoints []
] {
  Transform {
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
    center IS center
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    translation IS translation
    children [
      Group { children IS viewpoints }
      Group { children IS skeleton }
      Group { children IS skin }
    ]
  }
}
"""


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


@dataclass(frozen=True)
class Part:
    """A drawable primitive in the joint's frame: shape, size, centre, VRML rotation."""

    shape: str  # "cylinder" (radius, height), "sphere" (radius), "box" (x, y, z), "ellipsoid"
    size: tuple[float, ...]
    center: Float
    rotation: Float


def _along(a: Float, b: Float) -> Float:
    """The VRML rotation turning +Y onto the direction a -> b."""
    d = (b - a) / max(float(np.linalg.norm(b - a)), 1e-9)
    axis = np.cross([0.0, 1.0, 0.0], d)
    angle = float(np.arccos(np.clip(d[1], -1.0, 1.0)))
    if np.linalg.norm(axis) < 1e-9:
        axis = np.array([1.0, 0.0, 0.0])
    return np.array([*(axis / np.linalg.norm(axis)), angle])


def body_parts(skeleton: Skeleton, j: int) -> list[Part]:
    """Capsule-ish bones from joint `j` to each child, a ball at the joint, a head, hands."""
    name, c = skeleton.names[j], skeleton.centers[j]
    s = skeleton.scale
    parts = []
    kids = [k for k in range(len(skeleton)) if skeleton.parents[k] == j]
    radius = BONE_RADIUS_M[skeleton.regions[j]] * s
    parts.append(Part("sphere", (radius,), c, np.array([0.0, 0.0, 1.0, 0.0])))
    for k in kids:
        end = skeleton.centers[k]
        length = float(np.linalg.norm(end - c))
        if length > 0.01 * s and name != "skullbase":
            r = BONE_RADIUS_M[skeleton.regions[k]] * s
            parts.append(Part("cylinder", (r, length), (c + end) / 2, _along(c, end)))
    if name == "skullbase":
        head = c + np.array([0.0, 0.012, -0.03]) * s
        size = (0.074 * s, 0.118 * s, 0.08 * s)
        parts.append(Part("ellipsoid", size, head, np.array([0.0, 0.0, 1.0, 0.0])))
    if name.endswith("_wrist") and not kids:
        elbow = skeleton.centers[skeleton.parents[j]]
        d = (c - elbow) / np.linalg.norm(c - elbow)
        size = (0.08 * s, 0.17 * s, 0.03 * s)
        parts.append(Part("box", size, c + d * 0.085 * s, _along(elbow, c)))
    if name.endswith("_midtarsal") and not kids:
        parts.append(Part("box", (0.09 * s, 0.05 * s, 0.16 * s), c + np.array([0, -0.02, 0.06]) * s,
                          np.array([0.0, 0.0, 1.0, 0.0])))  # fmt: skip
    return parts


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


def primitive_parts(primitives: tuple[Primitive, ...]) -> list[Part]:
    """Catalogue primitives as parts (sizes are extents; a cylinder stands on Y)."""
    out = []
    for p in primitives:
        center = np.array(p.offset_m)
        still = np.array([0.0, 0.0, 1.0, 0.0])
        if p.shape == "cylinder":
            out.append(Part("cylinder", (p.size_m[0] / 2, p.size_m[1]), center, still))
        elif p.shape == "sphere":
            out.append(Part("sphere", (p.size_m[0] / 2,), center, still))
        else:
            out.append(Part("box", p.size_m, center, still))
    return out


def _shape(w: Writer, part: Part, appearance: str) -> None:
    w.open("Transform {")
    w.line(f"translation {num(part.center)}")
    if part.rotation[3] != 0.0:
        w.line(f"rotation {num(part.rotation)}")
    if part.shape == "ellipsoid":
        w.line(f"scale {num(part.size)}")
    w.open("children Shape {")
    _appearance(w, appearance)
    if part.shape == "cylinder":
        w.line(f"geometry Cylinder {{ radius {num(part.size[:1])} height {num(part.size[1:])} }}")
    elif part.shape == "box":
        w.line(f"geometry Box {{ size {num(part.size)} }}")
    else:
        r = 1.0 if part.shape == "ellipsoid" else part.size[0]
        w.line(f"geometry Sphere {{ radius {num([r])} }}")
    w.close()
    w.close()


def _appearance(w: Writer, name: str) -> None:
    """DEF the appearance on its first use, USE it after."""
    if name in w.defined:
        w.line(f"appearance USE {name}")
        return
    w.defined.add(name)
    color = PROP_COLOR if name.startswith("prop_") else SKIN
    w.line(
        f"appearance DEF {name} Appearance {{ material Material {{ diffuseColor {num(color)} }} }}"
    )


def joint_def(h: HumanoidWorld, j: int) -> str:
    return f"{h.prefix}hanim_{h.skeleton.names[j]}"


def _face(w: Writer, h: HumanoidWorld) -> None:
    face = h.face
    w.open("Transform {")
    w.line(f"translation {num(face.origin_m)}")
    w.line(f"scale {num([face.scale] * 3)}")
    w.open("children [")
    for part in face.parts:
        w.open(f"DEF {h.prefix}face_{part.name} Shape {{")
        _appearance(w, f"{h.prefix}skin")
        w.open("geometry IndexedFaceSet {")
        w.line("creaseAngle 1.2")
        w.open(f"coord DEF {h.prefix}face_{part.name}_points Coordinate {{")
        w.block("point", rows(part.points.first.reshape(-1, 3)))
        w.close()
        w.block("coordIndex", (f"{a} {b} {c} -1," for a, b, c in part.triangles.tolist()))
        w.close()
        w.close()
    w.close("]")
    w.close()


def _joint(w: Writer, h: HumanoidWorld, j: int, kids: dict[int, list[int]]) -> None:
    sk = h.skeleton
    name = sk.names[j]
    w.open(f"DEF {joint_def(h, j)} Joint {{")
    w.line(f'name "{name}"')
    w.line(f"center {num(sk.centers[j])}")
    first = h.rotations[j].first
    if abs(first[3]) < 1.0:
        w.line(f"rotation {rotation_text(first)}")
    if j == 0:
        w.line(f"translation {num(h.root_translation.first - sk.centers[0] * 0)}")
    w.open("children [")
    segment = SEGMENT_NAMES.get(name, f"{name}_segment")
    w.open(f"DEF {joint_def(h, j)}_segment Segment {{")
    w.line(f'name "{segment}"')
    w.open("children [")
    for part in body_parts(sk, j):
        _shape(w, part, f"{h.prefix}skin")
    if name == "skullbase":
        _face(w, h)
    w.close("]")
    w.close()
    for k in kids.get(j, []):
        _joint(w, h, k, kids)
    w.close("]")
    w.close()


def _humanoid(w: Writer, h: HumanoidWorld) -> None:
    sk = h.skeleton
    kids: dict[int, list[int]] = {}
    for k in range(1, len(sk)):
        kids.setdefault(int(sk.parents[k]), []).append(k)
    w.open(f"DEF {h.prefix}hanim_humanoid Humanoid {{")
    w.line(f'name "{h.character.name}"')
    w.line('version "1.1"')
    w.line(f'info [ "humanoidVersion=1.1" "LOA={sk.loa}" "exported by studio {__version__}" ]')
    w.open("skeleton [")
    _joint(w, h, 0, kids)
    w.close("]")
    w.block("joints", (f"USE {joint_def(h, j)}" for j in range(len(sk))))
    w.block("segments", (f"USE {joint_def(h, j)}_segment" for j in range(len(sk))))
    w.close()


def _interpolator(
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


def _animations(w: Writer, world: World) -> list[str]:
    """Every interpolator, driven by the master clock; returns their ROUTEs."""
    d, routes = world.duration_s, list[str]()
    for h in world.humanoids:
        for j, curve in h.rotations.items():
            if curve.animated:
                jd = joint_def(h, j)
                _interpolator(
                    w, "Orientation", f"{jd}_rotation", curve, d, routes, f"{jd}.set_rotation"
                )
        if h.root_translation.animated:
            jd = joint_def(h, 0)
            _interpolator(
                w,
                "Position",
                f"{jd}_translation",
                h.root_translation,
                d,
                routes,
                f"{jd}.set_translation",
            )
        for part in h.face.parts:
            if part.points.animated:
                name = f"{h.prefix}face_{part.name}"
                _coordinate_morph(w, name, part.points, d, routes)
    for p in world.props:
        pd = f"prop_{def_name(p.prop.id)}"
        if p.translation.animated:
            _interpolator(
                w,
                "Position",
                f"{pd}_translation",
                p.translation,
                d,
                routes,
                f"{pd}.set_translation",
            )
        if p.rotation.animated:
            _interpolator(
                w, "Orientation", f"{pd}_rotation", p.rotation, d, routes, f"{pd}.set_rotation"
            )
    _scene_animations(w, world, routes)
    return routes


def _scene_animations(w: Writer, world: World, routes: list[str]) -> None:
    d = world.duration_s
    if world.camera_position.animated:
        _interpolator(
            w,
            "Position",
            "Camera_position",
            world.camera_position,
            d,
            routes,
            "Camera.set_position",
        )
    if world.camera_orientation.animated:
        _interpolator(
            w,
            "Orientation",
            "Camera_orientation",
            world.camera_orientation,
            d,
            routes,
            "Camera.set_orientation",
        )
    for light in world.lights:
        name = f"{light.role.value}_light"
        if light.location.animated:
            _interpolator(
                w, "Position", f"{name}_location", light.location, d, routes, f"{name}.set_location"
            )
        if light.color.animated:
            _interpolator(w, "Color", f"{name}_color", light.color, d, routes, f"{name}.set_color")
        if light.intensity.animated:
            _scalar(w, f"{name}_intensity", light.intensity, d, routes, f"{name}.set_intensity")


def _scalar(w: Writer, name: str, curve: Curve, d: float, routes: list[str], target: str) -> None:
    w.open(f"DEF {name} ScalarInterpolator {{")
    w.block("key", (f"{t / d:.5f}," for t in curve.times.tolist()))
    w.block("keyValue", rows(curve.values))
    w.close()
    routes.append(f"ROUTE Clock.fraction_changed TO {name}.set_fraction")
    routes.append(f"ROUTE {name}.value_changed TO {target}")


def _coordinate_morph(w: Writer, name: str, curve: Curve, d: float, routes: list[str]) -> None:
    w.open(f"DEF {name}_morph CoordinateInterpolator {{")
    w.block("key", (f"{t / d:.5f}," for t in curve.times.tolist()))
    w.block("keyValue", rows(curve.values.reshape(-1, 3)))
    w.close()
    routes.append(f"ROUTE Clock.fraction_changed TO {name}_morph.set_fraction")
    routes.append(f"ROUTE {name}_morph.value_changed TO {name}_points.set_point")


def _prop(w: Writer, p: PropWorld) -> None:
    pd = f"prop_{def_name(p.prop.id)}"
    w.open(f"DEF {pd} Transform {{")
    w.line(f"translation {num(p.translation.first)}")
    if abs(p.rotation.first[3]) < 1.0:
        w.line(f"rotation {rotation_text(p.rotation.first)}")
    w.open("children [")
    for part in primitive_parts(p.primitives):
        _shape(w, part, f"{pd}_look")
    w.close("]")
    w.close()


def _scene(w: Writer, world: World) -> None:
    w.line(
        f'WorldInfo {{ title "{_text(world.title)}" info [ "exported by studio {__version__}" ] }}'
    )
    w.line(
        f'NavigationInfo {{ type [ "EXAMINE" "ANY" ] headlight {"FALSE" if world.lights else "TRUE"} }}'
    )
    w.line(f"Background {{ skyColor [ {num(SKY_COLOR)} ] }}")
    w.open("DEF Camera Viewpoint {")
    w.line(f"position {num(world.camera_position.first)}")
    w.line(f"orientation {rotation_text(world.camera_orientation.first)}")
    w.line(f"fieldOfView {num([world.field_of_view_rad])}")
    w.line('description "director camera"')
    w.close()
    w.line("# The master clock: every track's keys are fractions of the project's duration.")
    w.line(
        f"DEF Clock TimeSensor {{ cycleInterval {num([world.duration_s])} loop FALSE startTime 0 }}"
    )
    for light in world.lights:
        w.open(f"DEF {light.role.value}_light PointLight {{")
        w.line(f"location {num(light.location.first)}")
        w.line(f"color {num(light.color.first)}")
        w.line(f"intensity {num(light.intensity.first)}")
        w.line("radius 100")
        w.close()
    for s in world.sounds:
        w.open(f"DEF {s.ident}_sound Sound {{")
        w.line(f"location {num(s.location)}")
        w.line("maxFront 40 maxBack 40")
        w.line(
            f'source DEF {s.ident}_audio AudioClip {{ url "{_text(s.url)}" startTime {num([s.start_s])} }}'
        )
        w.close()


def _text(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def write_vrml(world: World) -> bytes:
    """The whole world in the VRML97 classic encoding."""
    w = Writer()
    w.lines += [
        "#VRML V2.0 utf8",
        f"# {_comment(world.title)}",
        f"# Exported by the studio (studio {__version__}): H-Anim 1.1 humanoids on one master clock.",
    ]
    w.lines += PROTOS.splitlines()
    _scene(w, world)
    for h in world.humanoids:
        _humanoid(w, h)
    for p in world.props:
        _prop(w, p)
    routes = _animations(w, world)
    w.lines += routes
    w.lines.append("")
    return "\n".join(w.lines).encode("utf-8")


def _comment(text: str) -> str:
    return " ".join(text.split())

"""Writes a sampled world (studio.formats.world) as X3D 3.3 in the XML encoding.

The same world as the VRML97 export, for today's viewers: profile Immersive with the H-Anim
component, HAnimHumanoid/HAnimJoint/HAnimSegment/HAnimSite nodes named with HAnim 2.0 joint
names (`l_radiocarpal` for H-Anim 1.1's `l_wrist`), written with lxml.
"""

from __future__ import annotations

import numpy as np
from lxml import etree

from studio import __version__
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.formats.world import looks as look
from studio.formats.world.looks import Part, looks, primitive_parts, turned
from studio.formats.world.records import Curve, HumanoidWorld, PropWorld, World, def_name
from studio.formats.world.scene import camera_def, lens_runs, lenses
from studio.formats.write.vrml97.text import num, rotation_text

Element = etree._Element


def _values(values: np.ndarray) -> str:
    flat = np.round(np.asarray(values, np.float64), 4).ravel() + 0.0
    return " ".join(f"{v:.4f}" for v in flat.tolist())


class _Doc:
    def __init__(self) -> None:
        self.defined: set[str] = set()
        self.routes: list[tuple[str, str, str, str]] = []

    def appearance(
        self, shape: Element, name: str, color: tuple[float, float, float] | None = None
    ) -> None:
        if name in self.defined:
            etree.SubElement(shape, "Appearance", USE=name)
            return
        self.defined.add(name)
        appearance = etree.SubElement(shape, "Appearance", DEF=name)
        fields = look.material(color or look.SKIN)
        etree.SubElement(appearance, "Material", {k: num(v) for k, v in fields.items()})

    def unit(
        self, parent: Element, name: str, color: look.Color, kind: str, **geometry: str
    ) -> None:
        """A unit shape (ball, tube) in one look: DEF'd on its first use, USEd after."""
        if f"{name}_{kind}" in self.defined:
            etree.SubElement(parent, "Shape", USE=f"{name}_{kind}")
            return
        self.defined.add(f"{name}_{kind}")
        shape = etree.SubElement(parent, "Shape", DEF=f"{name}_{kind}")
        self.appearance(shape, name, color)
        tag = "Sphere" if kind == "ball" else "Cylinder"
        etree.SubElement(shape, tag, geometry)

    def piece(self, parent: Element, piece: look.Piece, skeleton: Skeleton, name: str) -> None:
        """One piece of the figure's dress (looks.dress): two half-balls and a tube, or a box."""
        centre, rotation = look.piece_pose(piece, skeleton)
        rx, ry, rz, length = piece.scale_len
        t = etree.SubElement(parent, "Transform", translation=num(centre))
        if rotation[3] != 0.0:
            t.set("rotation", num(rotation))
        if piece.shape == "box":
            shape = etree.SubElement(t, "Shape")
            self.appearance(shape, name, piece.color)
            etree.SubElement(shape, "Box", size=num([rx, ry, rz]))
            return
        for y in [0.0, length] if length > 1e-4 else [0.0]:
            end = etree.SubElement(
                t, "Transform", translation=f"0 {num([y])} 0", scale=num([rx, ry, rz])
            )
            self.unit(end, name, piece.color, "ball", radius="1")
        if length > 1e-4:
            tube = etree.SubElement(
                t, "Transform", translation=f"0 {num([length / 2])} 0", scale=num([rx, length, rz])
            )
            self.unit(tube, name, piece.color, "tube", radius="1", height="1", top="false",
                      bottom="false")  # fmt: skip

    def part(
        self,
        parent: Element,
        part: Part,
        look: str,
        color: tuple[float, float, float] | None = None,
    ) -> None:
        t = etree.SubElement(parent, "Transform", translation=num(part.center))
        if part.rotation[3] != 0.0:
            t.set("rotation", num(part.rotation))
        if part.shape == "ellipsoid":
            t.set("scale", num(part.size))
        shape = etree.SubElement(t, "Shape")
        self.appearance(shape, look, color)
        if part.shape == "cylinder":
            etree.SubElement(
                shape, "Cylinder", radius=num(part.size[:1]), height=num(part.size[1:])
            )
        elif part.shape == "box":
            etree.SubElement(shape, "Box", size=num(part.size))
        else:
            r = 1.0 if part.shape == "ellipsoid" else part.size[0]
            etree.SubElement(shape, "Sphere", radius=num([r]))

    def interpolator(
        self, parent: Element, kind: str, name: str, curve: Curve, d: float, target: tuple[str, str]
    ) -> None:
        values = quat.to_axis_angle(curve.values) if kind == "Orientation" else curve.values
        etree.SubElement(
            parent,
            f"{kind}Interpolator",
            DEF=name,
            key=" ".join(f"{t / d:.5f}" for t in curve.times.tolist()),
            keyValue=_values(values),
        )
        self.routes.append(("Clock", "fraction_changed", name, "set_fraction"))
        self.routes.append((name, "value_changed", *target))


def _joint_def(h: HumanoidWorld, j: int) -> str:
    return f"{h.prefix}hanim_{h.skeleton.names_2_0[j]}"


def _face(doc: _Doc, parent: Element, h: HumanoidWorld) -> None:
    f = h.face
    t = etree.SubElement(parent, "Transform", translation=num(f.origin_m), scale=num([f.scale] * 3))
    for part in f.parts:
        shape = etree.SubElement(t, "Shape", DEF=f"{h.prefix}face_{part.name}")
        doc.appearance(shape, f"{h.prefix}skin")
        index = " ".join(f"{a} {b} {c} -1" for a, b, c in part.triangles.tolist())
        faces = etree.SubElement(shape, "IndexedFaceSet", creaseAngle="1.2", coordIndex=index)
        if len(part.colors):
            etree.SubElement(faces, "Color", color=_values(look.shown_all(part.colors)))
        etree.SubElement(
            faces,
            "Coordinate",
            DEF=f"{h.prefix}face_{part.name}_points",
            point=_values(part.points.first),
        )


def _joint(
    doc: _Doc, parent: Element, h: HumanoidWorld, j: int, kids: dict[int, list[int]]
) -> None:
    sk = h.skeleton
    joint = etree.SubElement(
        parent, "HAnimJoint", DEF=_joint_def(h, j), name=sk.names_2_0[j], center=num(sk.centers[j])
    )
    if j == 0:
        joint.set("containerField", "skeleton")
        joint.set("translation", num(h.root_translation.first))
    first = h.rotations[j].first
    if abs(first[3]) < 1.0:
        joint.set("rotation", rotation_text(first))
    segment = etree.SubElement(
        joint, "HAnimSegment", DEF=f"{_joint_def(h, j)}_segment", name=f"{sk.names_2_0[j]}_segment"
    )
    shirt = look.SHIRTS[h.index % len(look.SHIRTS)]
    names = look.figure_looks(shirt)
    for piece in look.dress(sk, shirt):
        if piece.joint == j:
            doc.piece(segment, piece, sk, f"{h.prefix}{names[piece.color]}")
    if sk.names[j] == "skullbase":
        _face(doc, segment, h)
    for k in kids.get(j, []):
        _joint(doc, joint, h, k, kids)


def _humanoid(doc: _Doc, scene: Element, h: HumanoidWorld) -> None:
    sk = h.skeleton
    kids: dict[int, list[int]] = {}
    for k in range(1, len(sk)):
        kids.setdefault(int(sk.parents[k]), []).append(k)
    node = etree.SubElement(
        scene,
        "HAnimHumanoid",
        DEF=f"{h.prefix}hanim_humanoid",
        name=h.character.name,
        version="2.0",
    )
    node.set("info", f'"humanoidVersion=2.0" "LOA={sk.loa}"')
    _joint(doc, node, h, 0, kids)
    for j in range(len(sk)):
        etree.SubElement(node, "HAnimJoint", USE=_joint_def(h, j), containerField="joints")
    for j in range(len(sk)):
        etree.SubElement(
            node, "HAnimSegment", USE=f"{_joint_def(h, j)}_segment", containerField="segments"
        )


def _prop(doc: _Doc, scene: Element, p: PropWorld) -> None:
    pd = f"prop_{def_name(p.prop.id)}"
    t = etree.SubElement(scene, "Transform", DEF=pd, translation=num(p.translation.first))
    if turned(p):
        t.set("rotation", rotation_text(p.rotation.first))
    for part, (name, color) in zip(
        primitive_parts(p.primitives), looks(pd, p.primitives), strict=True
    ):
        doc.part(t, part, name, color or look.prop_colour(p.prop.kind))


def _environment(scene: Element, world: World) -> None:
    etree.SubElement(
        scene, "WorldInfo", title=world.title, info=f'"exported by studio {__version__}"'
    )
    etree.SubElement(
        scene,
        "NavigationInfo",
        type='"EXAMINE" "ANY"',
        transitionType='"TELEPORT"',  # a cut to another lens's Viewpoint is a cut
        headlight="false",  # lit by the scene's own lights, as the preview is
    )
    etree.SubElement(scene, "Background", skyColor=num(look.SKY_COLOR))
    for k, fov in enumerate(lenses(world)):
        etree.SubElement(
            scene,
            "Viewpoint",
            DEF=camera_def(k),
            position=num(world.camera_position.first),
            orientation=rotation_text(world.camera_orientation.first),
            fieldOfView=num([fov]),
            description=f"director camera{f' (lens {k + 1})' if k else ''}",
        )
    scene.append(
        etree.Comment(" The master clock: every key is a fraction of the project's duration. ")
    )
    etree.SubElement(
        scene,
        "TimeSensor",
        DEF="Clock",
        cycleInterval=num([world.duration_s]),
        loop="false",
        startTime="0",
    )
    etree.SubElement(
        scene,
        "DirectionalLight",
        DEF="ambient_light",
        color=num(look.viewer_ambient()),
        ambientIntensity="1",
        intensity="0",
    )
    for light in world.lights:
        etree.SubElement(
            scene,
            "PointLight",
            DEF=f"{light.role.value}_light",
            location=num(light.location.first),
            color=num(light.color.first),
            intensity=num(look.scene_light(light.intensity.first)),
            radius="100",
        )
    _floor(scene, world)
    for s in world.sounds:
        sound = etree.SubElement(scene, "Sound", DEF=f"{s.ident}_sound", location=num(s.location))
        sound.set("maxFront", "40")
        sound.set("maxBack", "40")
        url = s.url.replace('"', "%22")
        etree.SubElement(
            sound, "AudioClip", DEF=f"{s.ident}_audio", url=f'"{url}"', startTime=num([s.start_s])
        )


def _lens_cuts(doc: _Doc, scene: Element, world: World) -> None:
    """Every lens's Viewpoint moved as the camera is, and bound at its cuts (a TimeSensor active
    while it is seen): viewers do not all change a bound Viewpoint's fieldOfView."""
    cameras = [camera_def(k) for k in range(len(lenses(world)))]
    for field, curve in (
        ("position", world.camera_position),
        ("orientation", world.camera_orientation),
    ):
        if curve.animated:
            for c in cameras[1:]:
                doc.routes.append((f"Camera_{field}", "value_changed", c, f"set_{field}"))
    for n, (start, end, fov) in enumerate(lens_runs(world)[1:], 1):
        etree.SubElement(
            scene,
            "TimeSensor",
            DEF=f"lens_cut{n}",
            startTime=num([start]),
            cycleInterval=num([end - start]),
            loop="false",
        )
        doc.routes.append(
            (f"lens_cut{n}", "isActive", cameras[lenses(world).index(fov)], "set_bind")
        )


def _floor(scene: Element, world: World) -> None:
    """The preview's floor: a grid of whole metres in half-metre checks, around the last
    character (as the preview centres it) where it starts."""
    size = look.FLOOR_SIZE_M
    t = etree.SubElement(scene, "Transform", DEF="floor", translation=num(look.floor_corner(world)))
    shape = etree.SubElement(t, "Shape")
    appearance = etree.SubElement(shape, "Appearance")
    fields = look.material(look.FLOOR, False)
    etree.SubElement(appearance, "Material", {k: num(v) for k, v in fields.items()})
    etree.SubElement(appearance, "PixelTexture", image=look.floor_image())
    repeats = size / (2 * look.FLOOR_CHECK_M)
    etree.SubElement(appearance, "TextureTransform", scale=num([repeats, repeats]))
    cells = int(size) + 1
    etree.SubElement(
        shape,
        "ElevationGrid",
        xDimension=str(cells),
        zDimension=str(cells),
        xSpacing="1",
        zSpacing="1",
        height=" ".join(["0"] * cells * cells),
    )


def _animations(doc: _Doc, scene: Element, world: World) -> None:
    d = world.duration_s
    for h in world.humanoids:
        for j, curve in h.rotations.items():
            if curve.animated:
                jd = _joint_def(h, j)
                doc.interpolator(
                    scene, "Orientation", f"{jd}_rotation", curve, d, (jd, "set_rotation")
                )
        if h.root_translation.animated:
            jd = _joint_def(h, 0)
            doc.interpolator(
                scene,
                "Position",
                f"{jd}_translation",
                h.root_translation,
                d,
                (jd, "set_translation"),
            )
        for part in h.face.parts:
            if part.points.animated:
                name = f"{h.prefix}face_{part.name}"
                doc.interpolator(
                    scene,
                    "Coordinate",
                    f"{name}_morph",
                    part.points,
                    d,
                    (f"{name}_points", "set_point"),
                )
    for p in world.props:
        pd = f"prop_{def_name(p.prop.id)}"
        if p.translation.animated:
            doc.interpolator(
                scene, "Position", f"{pd}_translation", p.translation, d, (pd, "set_translation")
            )
        if p.rotation.animated:
            doc.interpolator(
                scene, "Orientation", f"{pd}_rotation", p.rotation, d, (pd, "set_rotation")
            )
    if world.camera_position.animated:
        doc.interpolator(
            scene,
            "Position",
            "Camera_position",
            world.camera_position,
            d,
            ("Camera", "set_position"),
        )
    if world.camera_orientation.animated:
        doc.interpolator(
            scene,
            "Orientation",
            "Camera_orientation",
            world.camera_orientation,
            d,
            ("Camera", "set_orientation"),
        )
    _lens_cuts(doc, scene, world)
    for light in world.lights:
        name = f"{light.role.value}_light"
        level = Curve(light.intensity.times, look.scene_light(light.intensity.values))
        for kind, field, curve in (
            ("Position", "location", light.location),
            ("Color", "color", light.color),
            ("Scalar", "intensity", level),
        ):
            if curve.animated:
                doc.interpolator(scene, kind, f"{name}_{field}", curve, d, (name, f"set_{field}"))


def x3d_bytes(world: World) -> bytes:
    """The whole world as an X3D 3.3 XML document."""
    root = etree.Element("X3D", profile="Immersive", version="3.3")
    head = etree.SubElement(root, "head")
    etree.SubElement(head, "component", name="H-Anim", level="1")
    etree.SubElement(head, "meta", name="title", content=world.title)
    etree.SubElement(head, "meta", name="generator", content=f"studio {__version__}")
    scene = etree.SubElement(root, "Scene")
    doc = _Doc()
    _environment(scene, world)
    for h in world.humanoids:
        _humanoid(doc, scene, h)
    for p in world.props:
        _prop(doc, scene, p)
    _animations(doc, scene, world)
    for a, fa, b, fb in doc.routes:
        etree.SubElement(scene, "ROUTE", fromNode=a, fromField=fa, toNode=b, toField=fb)
    body: bytes = etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="UTF-8")
    doctype = (
        b'<!DOCTYPE X3D PUBLIC "ISO//Web3D//DTD X3D 3.3//EN"'
        b' "http://www.web3d.org/specifications/x3d-3.3.dtd">\n'
    )
    declaration, rest = body.split(b"\n", 1)
    return declaration + b"\n" + doctype + rest

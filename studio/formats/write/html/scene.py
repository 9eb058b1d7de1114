"""The X3D export's <Scene> as X3DOM reads it inside an HTML page: H-Anim nodes as the
Transforms and Groups they are (x3dom.js has no H-Anim component), no sound nodes and no
TimeSensors (the page's player drives every interpolator, binds the Viewpoint of each cut and
plays the audio itself), every element written with an end tag (an HTML parser ignores
`<Transform/>`'s slash)."""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from studio.formats.world.records import World
from studio.formats.write.x3d import x3d_bytes

_AS = {"HAnimHumanoid": "Transform", "HAnimJoint": "Transform", "HAnimSite": "Transform"}
_AS_GROUP = {"HAnimSegment": "Group"}
_HANIM_ONLY = ("name", "info", "version", "containerField")
_NOT_PLAYED = ("Sound", "AudioClip", "TimeSensor")


def _plain_hanim(scene: etree._Element) -> None:
    """HAnim nodes as Transform/Group; the humanoids' joints/segments lists (USEs) dropped."""
    for node in list(scene.iter("HAnimJoint", "HAnimSegment", "HAnimSite")):
        if node.get("USE") is not None and node.get("containerField") in ("joints", "segments"):
            parent = node.getparent()
            assert parent is not None
            parent.remove(node)
    for node in scene.iter(*_AS, *_AS_GROUP):
        node.tag = _AS.get(str(node.tag), _AS_GROUP.get(str(node.tag), str(node.tag)))
        for name in _HANIM_ONLY:
            if name in node.attrib:
                del node.attrib[name]


@dataclass(frozen=True)
class Bind:
    """A Viewpoint bound from `start_s` to `end_s` (a lens cut of the director's camera)."""

    start_s: float
    end_s: float
    viewpoint: str


@dataclass(frozen=True)
class PageScene:
    text: str
    """`<scene>...</scene>`."""
    binds: list[Bind]
    first_viewpoint: str
    """The Viewpoint seen where no Bind is."""


def _binds(scene: etree._Element) -> list[Bind]:
    """Each TimeSensor whose isActive binds a Viewpoint, as the time span it binds it."""
    sensors = {str(n.get("DEF")): n for n in scene.iter("TimeSensor")}
    binds = []
    for route in scene.iter("ROUTE"):
        sensor = sensors.get(str(route.get("fromNode")))
        if sensor is not None and route.get("toField") == "set_bind":
            start = float(sensor.get("startTime", "0"))
            end = start + float(sensor.get("cycleInterval", "1"))
            binds.append(Bind(start, end, str(route.get("toNode"))))
    return sorted(binds, key=lambda b: b.start_s)


def _without_clock(scene: etree._Element) -> None:
    sensors = {str(n.get("DEF")) for n in scene.iter("TimeSensor")}
    for route in list(scene.iter("ROUTE")):
        if route.get("fromNode") in sensors:
            scene.remove(route)
    for node in list(scene.iter(*_NOT_PLAYED)):
        parent = node.getparent()
        if parent is not None:
            parent.remove(node)


def _floor_as_faces(scene: etree._Element) -> None:
    """ElevationGrids (the floor) as the one textured quad they are: X3DOM draws no
    ElevationGrid with a PixelTexture (the floor was missing from the page)."""
    for grid in list(scene.iter("ElevationGrid")):
        width = (int(grid.get("xDimension", "2")) - 1) * float(grid.get("xSpacing", "1"))
        depth = (int(grid.get("zDimension", "2")) - 1) * float(grid.get("zSpacing", "1"))
        faces = etree.Element("IndexedFaceSet", solid="false", coordIndex="0 1 2 3 -1")
        corners = f"0 0 0, 0 0 {depth:g}, {width:g} 0 {depth:g}, {width:g} 0 0"
        etree.SubElement(faces, "Coordinate", point=corners)
        etree.SubElement(faces, "TextureCoordinate", point="0 0, 0 1, 1 1, 1 0")
        parent = grid.getparent()
        assert parent is not None
        parent.replace(grid, faces)


def x3dom_scene(world: World) -> PageScene:
    """The world's <Scene> for an X3DOM page, and the Viewpoints its cuts bind."""
    root = etree.fromstring(x3d_bytes(world))
    scene = root.find("Scene")
    assert scene is not None
    _plain_hanim(scene)
    _floor_as_faces(scene)
    binds = _binds(scene)
    viewpoint = scene.find("Viewpoint")
    first = str(viewpoint.get("DEF")) if viewpoint is not None else ""
    _without_clock(scene)
    for comment in list(scene.iter(etree.Comment)):
        parent = comment.getparent()
        if parent is not None:
            parent.remove(comment)
    # X3DOM culls by bounding volumes it does not update when the player moves a joint: parts
    # near the root were left where they stood at the first frame.
    # Its default "linear" gamma correction would brighten colours the writer already gave as a
    # viewer without one shows them (the preview's look): none, as view3dscene.
    scene.insert(
        0, etree.Element("Environment", frustumCulling="false", gammaCorrectionDefault="none")
    )
    for node in scene.iter():
        if node.text is None:
            node.text = ""  # an end tag for every element
    scene.tag = "scene"
    return PageScene(etree.tostring(scene, encoding="unicode", pretty_print=True), binds, first)

"""The scene around the figures in VRML97: world info, the sky, the director's camera as one
Viewpoint, the master clock, the ambient and three point lights (no headlight), the floor and
Sounds, and the camera's and lights' interpolators; the looks are studio.formats.world.looks."""

from __future__ import annotations

from studio import __version__
from studio.formats.world import looks
from studio.formats.world.records import Curve, World
from studio.formats.world.scene import camera_def, lens_runs, lenses
from studio.formats.write.vrml97.text import (
    Writer,
    num,
    quoted,
    rotation_text,
    write_interpolator,
    write_scalar,
)


def write_scene(w: Writer, world: World) -> None:
    """World info, navigation, background, the camera, the master clock, lights and sounds."""
    w.line(
        f'WorldInfo {{ title "{quoted(world.title)}" info [ "exported by studio {__version__}" ] }}'
    )
    # The scene is lit by its own lights (the director's, else the preview's defaults).
    w.line('NavigationInfo { type [ "EXAMINE" "ANY" ] headlight FALSE }')
    w.line(f"Background {{ skyColor [ {num(looks.SKY_COLOR)} ] }}")
    for k, fov in enumerate(lenses(world)):
        w.open(f"DEF {camera_def(k)} Viewpoint {{")
        w.line(f"position {num(world.camera_position.first)}")
        w.line(f"orientation {rotation_text(world.camera_orientation.first)}")
        w.line(f"fieldOfView {num([fov])}")
        w.line(f'description "director camera{f" (lens {k + 1})" if k else ""}"')
        w.close()
    w.line("# The master clock: every track's keys are fractions of the project's duration.")
    w.line(
        f"DEF Clock TimeSensor {{ cycleInterval {num([world.duration_s])} loop FALSE startTime 0 }}"
    )
    w.line(
        f"DEF ambient_light DirectionalLight {{ color {num(looks.viewer_ambient())}"
        " ambientIntensity 1 intensity 0 }"
    )
    for light in world.lights:
        w.open(f"DEF {light.role.value}_light PointLight {{")
        w.line(f"location {num(light.location.first)}")
        w.line(f"color {num(light.color.first)}")
        w.line(f"intensity {num(looks.scene_light(light.intensity.first))}")
        w.line("radius 100")
        w.close()
    write_floor(w, world)
    for s in world.sounds:
        w.open(f"DEF {s.ident}_sound Sound {{")
        w.line(f"location {num(s.location)}")
        w.line("maxFront 40 maxBack 40")
        w.line(
            f'source DEF {s.ident}_audio AudioClip {{ url "{quoted(s.url)}" startTime {num([s.start_s])} }}'
        )
        w.close()


def write_scene_animations(w: Writer, world: World, routes: list[str]) -> None:
    """Interpolators of the camera's and the lights' animated fields, on the master clock."""
    d = world.duration_s
    if world.camera_position.animated:
        write_interpolator(
            w,
            "Position",
            "Camera_position",
            world.camera_position,
            d,
            routes,
            "Camera.set_position",
        )
    if world.camera_orientation.animated:
        write_interpolator(
            w,
            "Orientation",
            "Camera_orientation",
            world.camera_orientation,
            d,
            routes,
            "Camera.set_orientation",
        )
    cameras = [camera_def(k) for k in range(len(lenses(world)))]
    for field, curve in (
        ("position", world.camera_position),
        ("orientation", world.camera_orientation),
    ):
        if curve.animated:
            name = f"Camera_{field}"
            routes += [f"ROUTE {name}.value_changed TO {c}.set_{field}" for c in cameras[1:]]
    # Each lens is bound at its cuts (a TimeSensor active while it is seen).
    for n, (start, end, fov) in enumerate(lens_runs(world)[1:], 1):
        lens = cameras[lenses(world).index(fov)]
        w.line(
            f"DEF lens_cut{n} TimeSensor {{ startTime {num([start])}"
            f" cycleInterval {num([end - start])} loop FALSE }}"
        )
        routes.append(f"ROUTE lens_cut{n}.isActive TO {lens}.set_bind")
    for light in world.lights:
        name = f"{light.role.value}_light"
        if light.location.animated:
            write_interpolator(
                w, "Position", f"{name}_location", light.location, d, routes, f"{name}.set_location"
            )
        if light.color.animated:
            write_interpolator(
                w, "Color", f"{name}_color", light.color, d, routes, f"{name}.set_color"
            )
        if light.intensity.animated:
            level = Curve(light.intensity.times, looks.scene_light(light.intensity.values))
            write_scalar(w, f"{name}_intensity", level, d, routes, f"{name}.set_intensity")


def write_floor(w: Writer, world: World) -> None:
    """The preview's floor: a grid of whole metres (lit at every corner) in half-metre checks,
    around the last character (as the preview centres it) where it starts."""
    size = looks.FLOOR_SIZE_M
    corner = looks.floor_corner(world)
    cells = int(size)
    fields = " ".join(f"{k} {num(v)}" for k, v in looks.material(looks.FLOOR, False).items())
    w.open(f"DEF floor Transform {{ translation {num(corner)}")
    w.open("children Shape {")
    w.open("appearance Appearance {")
    w.line(f"material Material {{ {fields} }}")
    w.line(f"texture PixelTexture {{ image {looks.floor_image()} }}")
    repeats = size / (2 * looks.FLOOR_CHECK_M)
    w.line(f"textureTransform TextureTransform {{ scale {num([repeats, repeats])} }}")
    w.close()
    w.open("geometry ElevationGrid {")
    w.line(f"xDimension {cells + 1} zDimension {cells + 1} xSpacing 1 zSpacing 1")
    w.line(f"height [ {' '.join(['0'] * (cells + 1) ** 2)} ]")
    w.close()
    w.close()
    w.close()

"""The scene around the figures in VRML97: world info, background, the director's camera as one
Viewpoint, the master clock, PointLights and Sounds, and the camera's and lights' interpolators."""

from __future__ import annotations

from studio import __version__
from studio.formats.world.looks import SKY_COLOR
from studio.formats.world.records import World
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
            write_scalar(
                w, f"{name}_intensity", light.intensity, d, routes, f"{name}.set_intensity"
            )

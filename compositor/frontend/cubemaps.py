"""The files of a cube map texture unit, as OGRE names them."""
from __future__ import annotations

from compositor.defs.model import TextureUnitDef

#: OGRE's file suffixes of a cube map's faces, in GL's face order.
CUBE_SUFFIXES = ("_rt", "_lf", "_up", "_dn", "_fr", "_bk")


def cube_face_files(tu: TextureUnitDef) -> list[str] | None:
    """The six face files of a cube map unit in GL's order, or None when the
    unit names one file (a cube DDS). OGRE's six names come as front, back,
    left, right, up, down; one name of a non-DDS image stands for its six
    suffixed files."""
    args = tu.attributes.get("cubic_texture")
    if args and len(args) == 7:
        front, back, left, right, up, down = args[:6]
        return [right, left, up, down, front, back]
    name = tu.texture or ""
    if name.lower().endswith(".dds"):
        return None
    stem, dot, ext = name.rpartition(".")
    if not dot:
        stem, ext = name, ""
    return [f"{stem}{suffix}{dot}{ext}" for suffix in CUBE_SUFFIXES]

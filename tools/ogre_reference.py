"""The reference scene's lighting, as ../shared/ogre-renders/README.md gives it,
for the tools that drive OGRE 1.12 itself (Debian's /usr/bin/python3 with
python3-ogre-1.12): tools/ogre_bench.py and tools/ogre_render.py. One place, so
a benchmark and a reference render cannot light the scene differently.
"""
from __future__ import annotations

#: ambient 0.2; one directional light of diffuse 0.8 towards (0.3, -0.5, -1), world space
AMBIENT = 0.2
DIFFUSE = 0.8
DIRECTION = (0.3, -0.5, -1.0)


def light_scene(Ogre, scn) -> None:
    """Give the scene manager ``scn`` the reference scene's ambient and light."""
    scn.setAmbientLight(Ogre.ColourValue(AMBIENT, AMBIENT, AMBIENT))
    light = scn.createLight()
    light.setType(Ogre.Light.LT_DIRECTIONAL)
    light.setDiffuseColour(Ogre.ColourValue(DIFFUSE, DIFFUSE, DIFFUSE))
    node = scn.getRootSceneNode().createChildSceneNode()
    node.attachObject(light)
    node.setDirection(Ogre.Vector3(*DIRECTION), Ogre.Node.TS_WORLD)

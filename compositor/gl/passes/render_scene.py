"""``render_scene``: draws every mesh of the scene with its material, into
the pass's target. The draws depend on the scene, so the record's are made
by :class:`~compositor.gl.scenedraws.SceneDraws` whenever the scene
changes; here the record and its framebuffer are made once."""
from __future__ import annotations

from compositor.gl.passes.context import PassContext
from compositor.gl.passes.draw import draw_run
from compositor.gl.passes.registry import Record, register
from compositor.graph.model import PassNode


def record_render_scene(p: PassNode, pc: PassContext) -> Record:
    f, _, _ = pc.framebuffers.for_pass(p)
    rec = Record(p, lambda: None)
    rec.run = draw_run(f, rec, pc)      # draws filled per scene
    pc.scene.add(rec)
    return rec


register("render_scene", record_render_scene)

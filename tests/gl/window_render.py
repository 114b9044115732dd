"""Run by test_gl_window.py in a subprocess with a display (Xvfb): renders
two chains into a glfw window's default framebuffer with the same graph and
executor as headless rendering, and saves what the window shows."""
from __future__ import annotations

import sys
from pathlib import Path

import glfw
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "graph"))


def main(out: Path) -> int:
    from graph_defs import LOCATIONS, compositor, library, output, quad, simple_scene

    from compositor.api import Resources
    from compositor.gl.context import GLContext
    if not glfw.init():
        print("glfw.init failed", file=sys.stderr)
        return 3
    hints = ((glfw.CONTEXT_VERSION_MAJOR, 3), (glfw.CONTEXT_VERSION_MINOR, 3),
             (glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE), (glfw.OPENGL_FORWARD_COMPAT, True),
             (glfw.VISIBLE, False))
    for k, v in hints:
        glfw.window_hint(k, v)
    win = glfw.create_window(64, 48, "compositor test", None, None)
    glfw.make_context_current(win)
    glctx = GLContext.from_current()
    res = Resources.from_library(library(compositor("A", output(quad("T/Gradient")))),
                                 LOCATIONS, context=glctx)
    size = glfw.get_framebuffer_size(win)
    quad_graph = res.compile(["A"], size, target=glctx.screen)
    np.save(out / "quad.npy", quad_graph.render().image)
    scene_graph = res.compile([], size, target=glctx.screen)
    np.save(out / "scene.npy", scene_graph.render(simple_scene()).image)
    glfw.swap_buffers(win)
    # A resized window: the graph is rebuilt for the new framebuffer size.
    import time
    glfw.set_window_size(win, 40, 30)
    deadline = time.time() + 5
    while glfw.get_framebuffer_size(win) != (40, 30) and time.time() < deadline:
        glfw.poll_events()
        time.sleep(0.01)
    scene_graph.resize(glfw.get_framebuffer_size(win))
    img = scene_graph.render(simple_scene()).image
    np.save(out / "resized.npy", img)
    err = glctx.ctx.error
    quad_graph.release()
    scene_graph.release()
    res.release()
    glfw.terminate()
    print(err)
    return 0 if err == "GL_NO_ERROR" else 4


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))

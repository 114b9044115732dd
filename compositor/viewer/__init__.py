"""The interactive sample browser (``compositor view``): a glfw window on the
same render graph as headless rendering, with a free-look camera, technique /
filter / scene switching, a Dear ImGui parameter panel, an overlay of per-pass
times, screenshots and hot reload of scripts, shaders and images.

The behaviour is a state machine (:mod:`.state`, :mod:`.input`,
:mod:`.camera`) that tests drive without a window; :mod:`.app` is the loop
around it. ``docs/viewer.md`` describes keys, panel, overlay and hot reload.

    from compositor.viewer.app import ViewerApp, ViewerOptions
    with ViewerApp(ViewerOptions(picks={"technique": "Crytek"}, size=(800, 600))) as app:
        app.run()
"""

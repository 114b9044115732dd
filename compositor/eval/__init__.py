"""Ground truth and evaluation: the ray-traced reference AO, metrics and the report.

- :mod:`~compositor.eval.reference`: the AO definition, :func:`bake_reference`
  (images, cached) and :func:`ambient_occlusion` (points); built on
  :mod:`~compositor.eval.directions` (directions), :mod:`~compositor.eval.raycast`
  (Embree scene), :mod:`~compositor.eval.primary` (pixels as the G-buffer sees
  them), :mod:`~compositor.eval.cache` and :mod:`~compositor.eval.progress`.
- :mod:`~compositor.eval.metrics`: RMSE, MAE, PSNR, SSIM, FLIP on the pixels with geometry.
- :mod:`~compositor.eval.records`, :mod:`~compositor.eval.pareto`,
  :mod:`~compositor.eval.plots`, :mod:`~compositor.eval.report`: report.json,
  report.md, pareto.png, sheet.png; :mod:`~compositor.eval.evaluate` turns
  rendered images into records.
- :mod:`~compositor.eval.shapes`: meshes with known AO (validation, benchmark).
- :mod:`~compositor.eval.scene_set`, :mod:`~compositor.eval.scene_eval`,
  :mod:`~compositor.eval.set_report`: ``evaluate --scenes`` (many scenes and
  radii, one report with an aggregate).
- :mod:`~compositor.eval.cluster` (in-process or a Dask cluster),
  :mod:`~compositor.eval.worker` (what a worker process keeps between tasks),
  :mod:`~compositor.eval.tiles` (a reference baked as bands of rows).

Nothing is imported here, so that ``import compositor.eval.metrics`` does not
load Embree, and the reference baker does not load matplotlib.
"""

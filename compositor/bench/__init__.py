"""The benchmarks' shared machinery: how a time is taken, how runs are
interleaved, how figures are summarised, compared and written.

Every benchmark of the project (``compositor bench``, ``tools/bench_*.py``,
``tests/shaders/bench_*.py``, ``python -m compositor.viewer.bench``, the
evaluation's round-robin timing) is a thin user of it:

- :mod:`compositor.bench.clock`: a time in milliseconds around work that is
  *finished* (``ctx.finish()`` before and after: llvmpipe's GL timer queries
  end before its threads have rasterised, so a wall clock around a finished
  pass is the truthful figure there) and a frame's own time
  (:func:`~compositor.bench.clock.frame_time`: the graph's per-pass sum in
  its timing mode, GL timer queries on real GPUs, else the frame's wall clock);
- :mod:`compositor.bench.runs`: interleaved rounds (every subject once per
  round, alternate rounds backwards, warm-ups dropped), so that a change in
  the shared machine's load hits every subject alike; medians and ratios;
- :mod:`compositor.bench.baseline`: frame times measured elsewhere, read
  from a ``compositor bench --json`` file, errors one located line;
- :mod:`compositor.bench.output`: the JSON the benchmarks print.

A clock is any ``() -> seconds`` callable (``time.perf_counter`` by default),
so the statistics are tested on a fake one. Nothing here asserts a speed.
"""

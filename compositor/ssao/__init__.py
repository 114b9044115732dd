"""What the SSAO sample's commands share: its techniques, filters, chains and
sliders as found in the scripts (:mod:`compositor.ssao.choices`), the techniques' texture fetches
(:mod:`compositor.ssao.fetches`), the constant kernels compiled into the
shaders (:mod:`compositor.ssao.kernels`), the fetch-floor pass
(:mod:`compositor.ssao.floor`) and the chains a bench or a sheet runs
(:mod:`compositor.ssao.chains`).
"""

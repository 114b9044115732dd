"""The cases of the numerical-stability sweep: what each sets, on which scene.

A :class:`Case` names a scene (a key of :func:`scene_builders`), the radius
of influence (given to the technique and to the reference alike, see
:mod:`compositor.eval.radius`), the parameters it sets, the size, a script
variant (:mod:`compositor.eval.variants`) and which chains it applies to.
:func:`cases` lists them in sweep order; ``quick`` marks the subset the
tests run (the extremes of every group), the rest fill in between.

Groups (issue 5, "Numerical stability"):

- ``nominal``: the Cornell box as the sample renders it, the baseline.
- ``radius``: world-space radius 1e-4 .. 1e4 scene units (the room is 10).
- ``scale``: the whole room scaled by 1e-6 .. 1e6, radius with it.
- ``near-far``: near/far 1e-3/1e3 (ratio 1e6), 1e-4/1e4 and 1e-3/1e5 (1e8),
  1e-6/1e3 (1e9) and 1e-3/1e9 (1e12), and the far plane just behind the
  back wall (depth w close to 1).
- ``grazing``: an open plane seen at 0 .. 89.9 degrees from its normal.
- ``background``: a sphere in the void (most pixels background), no geometry.
- ``discontinuity``: a plane one unit away before a wall 1000 (and 1e5) away.
- ``normals``: zero, NaN and flipped vertex normals given to the G-buffer,
  and zero and flipped ones in an OBJ file read by ``load_mesh``.
- ``float16``: the G-buffer's float32 surfaces in float16 (Cornell, a plane
  at 85 degrees, near/far 1e6, the room scaled so that depths reach 2.5e4
  and, beyond the half-float range, 2.5e5).
- ``field-of-view``: vertical fields of view of 0.05 .. 170 degrees.
- ``samples``: ``cSampleCount`` 1 .. 256 (Crytek, HemisphereMC,
  Volumetric), directions x steps 1 .. 256 and 2048 (HorizonBased),
  ``CREASE_RINGS`` 1 .. 7 (CreaseShading: 8 .. 224 samples), slices x steps
  (GTAO, the bitmasks) on their own tile and on the shared sequence
  (``cSequence`` 1), EdgeAwareFilter's normal edge, linear fit and radius edge at
  their ends.
- ``viewport``: 1x1, 3x2, 2x3 and the GL maximum width (and height), the
  other side as large as the memory budget allows (:func:`compositor.eval.stability.max_viewport`).
- ``screen-radius``: screen-space radius 1e-4 (below a pixel) .. 10 screen
  heights (larger than the screen).
- ``crytek-scaling``: Crytek at 256 samples, closed-form and iterative
  (``cIterativeScaling`` 1) sample lengths, s0 = 0.01 and 1e-6, and the
  largest difference between the two.

Besides the technique x filter cells every case applies to :data:`CHAINS`
(issue 13's declared chains that are no cell), on the same rules.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from compositor.eval import stability_scenes as ss
from compositor.eval.radius import RadiusSpec
from compositor.scene.model import Scene

DEFAULT_RADIUS = 2.0
#: The baseline case: every other case's bound allows the chain's error here.
NOMINAL = "nominal"
#: Crytek's iterative against closed-form lengths: the two sequences agree to
#: about an ulp per sample (docs/ssao.md), but a sample that moves by an ulp
#: can cross a pixel boundary and read another depth, changing its verdict
#: and the output by 2/n (Crytek maps a to min(2a, 1)). So the largest
#: difference may be a few such flips, SCALING_FLIPS * 2/n, while the mean
#: difference over the image, which a systematic drift of the lengths would
#: raise everywhere, must stay below SCALING_MEAN_TOLERANCE.
SCALING_FLIPS = 2
SCALING_MEAN_TOLERANCE = 1e-4


@dataclass(frozen=True)
class Case:
    name: str
    group: str
    scene: str
    params: tuple[tuple[str, float], ...] = ()
    radius: RadiusSpec = RadiusSpec.world(DEFAULT_RADIUS)
    #: None: the sweep's size; (w, h); "max-wide" / "max-tall": the GL maximum
    #: on one side, the memory budget's on the other.
    size: tuple[int, int] | str | None = None
    variant: str = ""
    #: Uniforms a chain must have for the case to apply to it.
    requires: tuple[str, ...] = ()
    #: Techniques the case applies to (empty: all).
    only: tuple[str, ...] = ()
    #: Measure the error against the ray-traced reference.
    reference: bool = True
    #: Instead: the largest difference from this case's image of the same chain,
    #: within ``tolerance``, and the mean difference within ``mean_tolerance``.
    compare_to: str = ""
    tolerance: float | None = None
    mean_tolerance: float | None = None
    #: False: the error is reported but not bounded (viewports smaller than
    #: the 4x4 tile, where every screen-space kernel spans the whole image
    #: and no technique has anything to resolve: these cases test addressing,
    #: NaN, Inf and range).
    bounded: bool = True
    #: Samples per pixel the case asks for (its Monte Carlo noise allowance).
    samples: int | None = None
    #: The case whose error (same chain) the bound allows: the moderate
    #: member of the group, against which growth at the extreme is measured
    #: (None: no baseline, only the trivial error).
    baseline: str | None = NOMINAL
    quick: bool = False
    what: str = ""

    def applies(self, technique: str, params: set[str]) -> bool:
        if self.only and technique not in self.only:
            return False
        return all(r in params for r in self.requires)


def _cornell_clip(near: float, far: float) -> Callable[[], Scene]:
    return lambda: ss.with_clip(ss.cornell(), near, far)


def scene_builders() -> dict[str, Callable[[], Scene]]:
    """Scene key -> builder (called once per sweep, the scene then shared)."""
    b: dict[str, Callable[[], Scene]] = {
        "cornell": ss.cornell,
        "cornell x0.001": lambda: ss.scaled(ss.cornell(), 1e-3),
        "cornell x1000": lambda: ss.scaled(ss.cornell(), 1e3),
        "cornell x10000": lambda: ss.scaled(ss.cornell(), 1e4),
        "cornell x1e-06": lambda: ss.scaled(ss.cornell(), 1e-6),
        "cornell x1e+06": lambda: ss.scaled(ss.cornell(), 1e6),
        "cornell near 1e-3 far 1e3": _cornell_clip(1e-3, 1e3),
        "cornell near 1e-4 far 1e4": _cornell_clip(1e-4, 1e4),
        "cornell near 1e-3 far 1e5": _cornell_clip(1e-3, 1e5),
        "cornell near 1e-6 far 1e3": _cornell_clip(1e-6, 1e3),
        "cornell near 1e-3 far 1e9": _cornell_clip(1e-3, 1e9),
        # the back wall is 25 units from the eye: w = 25 / 25.02 = 0.9992
        "cornell far at the back wall": _cornell_clip(0.1, 25.02),
        "sphere in the void": ss.sphere_in_void,
        "empty": ss.empty,
        "depth step 1:10": lambda: ss.depth_step(10.0),
        "depth step 1:1e3": lambda: ss.depth_step(1e3),
        "depth step 1:1e5": lambda: ss.depth_step(1e5),
        "cornell zero normals": lambda: ss.broken_normals(ss.cornell(), "zero"),
        "cornell NaN normals": lambda: ss.broken_normals(ss.cornell(), "nan"),
        "cornell flipped normals": lambda: ss.broken_normals(ss.cornell(), "flipped"),
        "cornell OBJ zero normals": lambda: ss.through_obj(ss.broken_normals(ss.cornell(),
                                                                             "zero")),
        "cornell OBJ flipped normals": lambda: ss.through_obj(
            ss.broken_normals(ss.cornell(), "flipped")),
    }
    for angle in GRAZING_ANGLES:
        b[f"plane at {angle:g} degrees"] = (lambda a=angle: ss.grazing_plane(a))
    for fovy in (0.05, 1.0, 120.0, 170.0):
        b[f"cornell fovy {fovy:g}"] = (lambda f=fovy: ss.with_camera(ss.cornell(), fovy=f))
    return b


GRAZING_ANGLES = (0.0, 45.0, 80.0, 85.0, 89.0, 89.9)


def cases() -> list[Case]:
    """Every case of the full sweep, in order (``quick`` ones are the tests')."""
    out: list[Case] = [Case(NOMINAL, "nominal", "cornell", quick=True, baseline=None,
                            what="the Cornell box with the sample's defaults")]
    for r, quick in ((1e-4, True), (1e-3, False), (1e-2, False), (1e-1, False), (1.0, False),
                     (10.0, False), (100.0, False), (1e3, False), (1e4, True)):
        # CreaseShading has no sample length; its range check (occluders
        # within cRange, fading out by 2 cRange) is its radius of influence.
        out.append(Case(f"radius {r:g}", "radius", "cornell", radius=RadiusSpec.world(r),
                        params=(("cRange", r),), quick=quick,
                        what=f"world-space radius {r:g} in a 10-unit room"))
    # Everything scales with the room: the radius and CreaseShading's range.
    for s, what in ((1e-3, "the room scaled to 1e-2 units"),
                    (1e3, "the room scaled to 1e4 units"),
                    (1e-6, "the room scaled to 1e-5 units"),
                    (1e6, "the room scaled to 1e7 units (float32 ulp about 1)")):
        out.append(Case(f"scale {s:.0e}".replace("e-0", "e-").replace("e+0", "e"), "scale",
                        f"cornell x{s:g}", radius=RadiusSpec.world(DEFAULT_RADIUS * s),
                        params=(("cRange", s),),
                        what=f"{what}, radius {DEFAULT_RADIUS * s:g}, cRange {s:g}"))
    out += [
        Case("near 1e-3 far 1e3", "near-far", "cornell near 1e-3 far 1e3", quick=True,
             what="near/far ratio 1e6"),
        Case("near 1e-4 far 1e4", "near-far", "cornell near 1e-4 far 1e4",
             what="near/far ratio 1e8"),
        Case("near 1e-3 far 1e5", "near-far", "cornell near 1e-3 far 1e5",
             what="near/far ratio 1e8, far plane far away"),
        Case("near 1e-6 far 1e3", "near-far", "cornell near 1e-6 far 1e3",
             what="near/far ratio 1e9 (the 24-bit depth buffer's resolution ~40 units)"),
        Case("near 1e-3 far 1e9", "near-far", "cornell near 1e-3 far 1e9",
             what="near/far ratio 1e12"),
        Case("far at the back wall", "near-far", "cornell far at the back wall",
             what="geometry at the far plane (depth w 0.9992)"),
    ]
    for angle in GRAZING_ANGLES:
        out.append(Case(f"grazing {angle:g} deg", "grazing", f"plane at {angle:g} degrees",
                        quick=angle in (80.0, 89.9),
                        baseline=NOMINAL if angle == 0.0 else "grazing 0 deg",
                        what=f"an open plane, view axis {angle:g} degrees from its normal"))
    out += [
        Case("sphere in the void", "background", "sphere in the void", quick=True,
             baseline=None, what="90% of the pixels without geometry"),
        Case("no geometry", "background", "empty", quick=True, baseline=None,
             what="every pixel background (no reference)"),
        Case("depth step 1:10", "discontinuity", "depth step 1:10",
             what="a plane at 1 before a wall at 10 (the group's baseline)"),
        Case("depth step 1:1e3", "discontinuity", "depth step 1:1e3", quick=True,
             baseline="depth step 1:10", what="a plane at 1 before a wall at 1000"),
        Case("depth step 1:1e5", "discontinuity", "depth step 1:1e5",
             baseline="depth step 1:10", what="a plane at 1 before a wall at 1e5"),
        Case("zero normals", "normals", "cornell zero normals", quick=True,
             what="every vertex normal (0, 0, 0), straight to the G-buffer"),
        Case("NaN normals", "normals", "cornell NaN normals",
             what="every vertex normal NaN, straight to the G-buffer"),
        Case("flipped normals", "normals", "cornell flipped normals", quick=True,
             what="every vertex normal negated, straight to the G-buffer"),
        Case("OBJ zero normals", "normals", "cornell OBJ zero normals",
             what="zero normals in an OBJ file, through load_mesh"),
        Case("OBJ flipped normals", "normals", "cornell OBJ flipped normals", quick=True,
             what="flipped normals in an OBJ file, through load_mesh"),
        Case("float16 G-buffer", "float16", "cornell", variant="float16", quick=True,
             what="SSAO/GBuffer mrt surfaces in float16 (RGBA16F, R16F)"),
        Case("float16 grazing 85 deg", "float16", "plane at 85 degrees", variant="float16",
             what="float16 G-buffer, open plane at 85 degrees"),
        Case("float16 near 1e-3 far 1e3", "float16", "cornell near 1e-3 far 1e3",
             variant="float16", what="float16 G-buffer, near/far 1e6"),
        Case("float16 scale 1e3", "float16", "cornell x1000", variant="float16",
             radius=RadiusSpec.world(2e3), params=(("cRange", 1e3),),
             what="float16 G-buffer, depths about 2.5e4 (half-float ulp 16 units)"),
        Case("float16 depth step 1:1e5", "float16", "depth step 1:1e5", variant="float16",
             baseline="depth step 1:10",
             what="float16 G-buffer, a wall beyond the half-float range behind a plane"),
        Case("float16 scale 1e4", "float16", "cornell x10000", variant="float16",
             radius=RadiusSpec.world(2e4), params=(("cRange", 1e4),), quick=True,
             what="float16 G-buffer, depths 2.5e5: beyond the half-float range (65504)"),
    ]
    for fovy, quick in ((0.05, False), (1.0, True), (120.0, False), (170.0, True)):
        out.append(Case(f"fovy {fovy:g}", "field-of-view", f"cornell fovy {fovy:g}",
                        quick=quick, what=f"vertical field of view {fovy:g} degrees"))
    for n in (1, 2, 4, 8, 16, 32, 64, 128, 256):
        out.append(Case(f"samples {n}", "samples", "cornell", params=(("cSampleCount", n),),
                        requires=("cSampleCount",), samples=n, quick=n in (1, 256),
                        what=f"cSampleCount {n}"))
    for d, s in ((1, 1), (2, 3), (4, 7), (8, 8), (16, 16), (32, 64)):
        out.append(Case(f"directions {d} x steps {s}", "samples", "cornell",
                        params=(("cNumDirections", d), ("cNumSteps", s)),
                        requires=("cNumDirections", "cNumSteps"), samples=d * s,
                        quick=(d, s) in ((1, 1), (16, 16)),
                        what=f"HorizonBased: {d * s} samples"))
    for sl, st in ((1, 1), (2, 8), (4, 16), (16, 32)):
        out.append(Case(f"slices {sl} x steps {st}", "samples", "cornell",
                        params=(("cSliceCount", sl), ("cStepsPerSide", st)),
                        requires=("cSliceCount", "cStepsPerSide"), samples=2 * sl * st,
                        quick=(sl, st) in ((1, 1), (16, 32)),
                        what=f"GTAO and the bitmasks: {2 * sl * st} samples"))
    for sl, st in ((1, 1), (2, 8), (16, 32)):
        out.append(Case(f"shared sequence, slices {sl} x steps {st}", "samples", "cornell",
                        params=(("cSequence", 1.0), ("cSliceCount", sl), ("cStepsPerSide", st)),
                        requires=("cSequence", "cSliceCount", "cStepsPerSide"),
                        samples=2 * sl * st, quick=(sl, st) in ((1, 1), (2, 8)),
                        what=f"GTAO and the bitmasks on the shared R2 sequence: "
                             f"{2 * sl * st} samples"))
    for t, g in ((0.0, 0.0), (0.0, 1.0), (1e-6, 1.0), (2.0, 1.0), (0.1, 0.5)):
        out.append(Case(f"edge filter: normal tolerance {t:g}, gradient correction {g:g}",
                        "samples", "cornell",
                        params=(("cNormalTolerance", t), ("cGradientCorrection", g)),
                        requires=("cNormalTolerance", "cGradientCorrection"),
                        quick=(t, g) in ((0.0, 0.0), (1e-6, 1.0)),
                        what="EdgeAwareFilter's normal edge and linear fit at their ends"))
    for q in (0.0, 1e-6, 1e6):
        out.append(Case(f"edge filter: radius tolerance {q:g}", "samples", "cornell",
                        params=(("cRadiusTolerance", q),), requires=("cRadiusTolerance",),
                        quick=q != 0.0,
                        what="EdgeAwareFilter's world-distance edge at its ends"))
    for m in (1, 4, 16):
        out.append(Case(f"march steps {m}", "samples", "cornell",
                        params=(("cMarchSteps", m),), requires=("cMarchSteps",),
                        samples=32, quick=m in (1, 16),
                        what=f"HemisphereMC marching {m} points per direction"))
    for t in (0.0, 1e-6, 1e6):
        out.append(Case(f"thickness {t:g}", "samples", "cornell",
                        params=(("cThickness", t),), requires=("cThickness",),
                        quick=t != 1e-6,
                        what=f"the bitmasks' thickness {t:g} r (0 = infinite)"))
    for rings in (1, 3, 5, 7):
        out.append(Case(f"crease rings {rings}", "samples", "cornell",
                        variant=f"crease-rings-{rings}", only=("CreaseShading",),
                        quick=rings in (1, 7),
                        what=f"CreaseShading: CREASE_RINGS {rings}, "
                             f"{4 * rings * (rings + 1)} samples"))
    out += [
        Case("viewport 1x1", "viewport", "cornell", size=(1, 1), quick=True, bounded=False,
             what="one pixel (error not bounded)"),
        Case("viewport 3x2", "viewport", "cornell", size=(3, 2), quick=True, bounded=False,
             what="smaller than a 4x4 tile (error not bounded)"),
        Case("viewport 2x3", "viewport", "cornell", size=(2, 3), bounded=False,
             what="portrait, smaller than a tile (error not bounded)"),
        Case("viewport max width", "viewport", "cornell", size="max-wide", quick=True,
             what="GL_MAX_TEXTURE_SIZE wide"),
        Case("viewport max height", "viewport", "cornell", size="max-tall",
             what="GL_MAX_TEXTURE_SIZE high"),
    ]
    # 0.06, the sample's default, first: the group's baseline
    for f, quick in ((0.06, False), (1e-4, True), (1e-3, False), (1e-2, False), (0.5, False),
                     (1.0, False), (10.0, True)):
        out.append(Case(f"screen radius {f:g}", "screen-radius", "cornell",
                        radius=RadiusSpec.screen(f), quick=quick,
                        baseline=NOMINAL if f == 0.06 else "screen radius 0.06",
                        what=f"screen-space radius {f:g} of the screen height"
                             + (" (below a pixel)" if f < 1e-3 else "")
                             + (" (larger than the screen)" if f > 1.0 else "")))
    for n, s0, quick in ((256, 1e-6, True), (256, 0.01, False), (32, 1e-6, False)):
        base = (("cSampleCount", n), ("cOffsetScale", s0))
        closed = f"crytek n {n} s0 {s0:g} closed form"
        out += [
            Case(closed, "crytek-scaling", "cornell", params=base + (("cIterativeScaling", 0),),
                 only=("Crytek",), quick=quick,
                 what=f"closed-form lengths r s0^(1-(i+1)/n), n {n}, s0 {s0:g}"),
            Case(f"crytek n {n} s0 {s0:g} iterative", "crytek-scaling", "cornell",
                 params=base + (("cIterativeScaling", 1),), only=("Crytek",), quick=quick,
                 what=f"Kajalin's iterative lengths l *= q, n {n}, s0 {s0:g}"),
            Case(f"crytek n {n} s0 {s0:g} iterative - closed", "crytek-scaling", "cornell",
                 params=base + (("cIterativeScaling", 1),), only=("Crytek",), quick=quick,
                 reference=False, compare_to=closed, tolerance=SCALING_FLIPS * 2.0 / n,
                 mean_tolerance=SCALING_MEAN_TOLERANCE,
                 what=f"|iterative - closed form|: max (at most {SCALING_FLIPS} sample "
                      f"flips, {SCALING_FLIPS * 2.0 / n:.3g}) and mean "
                      f"(< {SCALING_MEAN_TOLERANCE:g})"),
        ]
    return out


@dataclass(frozen=True)
class SweptChain:
    """A chain the sweep runs besides the sample's technique x filter cells:
    a declared chain's name or an ``A,B,C`` list, with the parameters it
    needs set before every case's own (a chain's records name it by
    :attr:`label`)."""

    chain: str
    params: tuple[tuple[str, float], ...] = ()

    @property
    def label(self) -> str:
        return self.chain + "".join(f" {k} {v:g}" for k, v in self.params)


#: Issue 13's chains that are no technique x filter cell of the sample: the
#: ratio-of-sums filters (RatioOfSums.chain), the temporal accumulations (run
#: for several frames each, :data:`compositor.eval.stability.TEMPORAL_FRAMES`)
#: and the edge-aware filter's /AnySize form at half resolution.
CHAINS: tuple[SweptChain, ...] = (
    SweptChain("SSAO/GTAO/EdgeAwareFilter/RatioOfSums"),
    SweptChain("SSAO/GTAO/EdgeAwareFilter/Separable/RatioOfSums"),
    SweptChain("SSAO/GTAO/Temporal/EdgeAwareFilter/RatioOfSums"),
    SweptChain("SSAO/GTAO/Temporal/EdgeAwareFilter/Separable/RatioOfSums"),
    SweptChain("SSAO/GBuffer,SSAO/GTAO,SSAO/Post/Temporal,SSAO/Post/EdgeAwareFilter",
               (("cTemporalNoise", 1.0),)),
    SweptChain("SSAO/GBuffer,SSAO/HalfResFiltered/GTAO,SSAO/Post/NoFilter"),
    # temporally upsampled half resolution (HalfResTemporal.chain): the
    # phase's half-resolution GTAO, its accumulation, and the 3x3 fill
    SweptChain("SSAO/GTAO/HalfRes/Temporal/RatioOfSums"),
    SweptChain("SSAO/GTAO/HalfRes/Temporal/Fill/RatioOfSums"),
    # the visibility bitmask phased alike: its own thickness arithmetic
    SweptChain("SSAO/VisibilityBitmask/HalfRes/Temporal/Fill/RatioOfSums"),
)


def select(all_cases: list[Case], quick: bool = False, names: list[str] | None = None,
           groups: list[str] | None = None) -> list[Case]:
    """The quick subset, or the cases whose name or group is given (with the
    cases a comparison needs)."""
    chosen = [c for c in all_cases if (c.quick or not quick)
              and (groups is None or c.group in groups)
              and (names is None or any(n.lower() in c.name.lower() for n in names))]
    by_name = {c.name: c for c in all_cases}
    need: set[str] = set()
    todo = list(chosen)
    while todo:                       # what comparisons and baselines need, transitively
        c = todo.pop()
        for n in (c.compare_to, c.baseline):
            if n and n not in need and by_name[n] not in chosen:
                need.add(n)
                todo.append(by_name[n])
    extra = [by_name[n] for n in need]
    return sorted(chosen + extra, key=all_cases.index)

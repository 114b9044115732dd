"""The SSAO kernel and noise textures: what each one holds and how it is made.

Every texture is small, 8-bit RGBA, meant for ``filtering none`` and wrap
addressing (fetch it with ``texelFetch``). A channel is one of:

- ``signed``: a value v in [-1, 1] stored as byte = round(255 (0.5 + 0.5 v));
  decode with ``t * 2.0 - 1.0`` (a unit vector decodes to within 0.01 of unit
  length; renormalise it if that matters);
- ``unsigned``: a value v in [0, 1] stored as byte = round(255 v); decode as is;
- ``one``: always 255 (unused).

The interleaving tile is 4x4 pixels for every interleaved technique (the 4x4
box filter averages exactly one tile). A tile pixel (col, row) = (x mod 4,
y mod 4) of integer pixel coordinates uses texel (col, row) of a 4x4 texture,
or row ``row * 4 + col`` of a 32x16 kernel texture (x = sample index).

The design of each texture is in its builder's docstring and in
``media/textures/README.md``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tools.cvt import Grouping, cell_area_fractions, multiclass_lloyd, uniform_disk
from tools.sampling import (BAYER4, OwenScramble, apply_matrix, bit_reverse, compose,
                            fibonacci_sphere,
                            is_zero_t_net, make_rng, malley, permutation, polar_disk, random_rotation,
                            sobol_matrix)

#: One seed per texture, so that changing one generator leaves the others' bytes alone.
SEEDS = {
    "crytek_planes": 0x5EED_0001,
    "hbao": 0x5EED_0002,
    "crease": 0x5EED_0003,
    "hemisphere": 0x5EED_0004,
    "volumetric": 0x5EED_0005,
}

TILE = 4                     # the interleaving tile is TILE x TILE pixels
KERNEL_SAMPLES = 32          # Crytek, HemisphereMC and Volumetric kernels (seed Table 1)
VOLUMETRIC_UNIFORM = 10240   # uniform samples per k-means kernel (the seed's Figure 1)


@dataclass(frozen=True)
class Channel:
    meaning: str
    encoding: str            # "signed" | "unsigned" | "one"


@dataclass
class KernelTexture:
    """A texture as values (before 8-bit encoding) plus what each channel means."""

    file: str
    technique: str
    summary: str
    values: np.ndarray                  # (H, W, 4) float64, each channel in its range
    channels: tuple[Channel, Channel, Channel, Channel]
    seed: int | None = None
    extras: dict = field(default_factory=dict, repr=False)

    @property
    def size(self) -> tuple[int, int]:
        """(width, height)."""
        return int(self.values.shape[1]), int(self.values.shape[0])

    def pixels(self) -> np.ndarray:
        """The (H, W, 4) uint8 pixels as written to the PNG."""
        return encode(self.values, tuple(c.encoding for c in self.channels))


def encode(values: np.ndarray, encodings: tuple[str, ...]) -> np.ndarray:
    values = np.asarray(values, dtype=np.float64)
    out = np.empty(values.shape, dtype=np.uint8)
    for c, enc in enumerate(encodings):
        v = values[..., c]
        if enc == "signed":
            b = np.rint((0.5 + 0.5 * v) * 255.0)
        elif enc == "unsigned":
            b = np.rint(v * 255.0)
        elif enc == "one":
            b = np.full(v.shape, 255.0)
        else:
            raise ValueError(f"unknown channel encoding {enc!r}")
        out[..., c] = np.clip(b, 0, 255).astype(np.uint8)
    return out


def decode(pixels: np.ndarray, encodings: tuple[str, ...]) -> np.ndarray:
    """What a shader reads back (as float64): the inverse of :func:`encode`."""
    t = np.asarray(pixels, dtype=np.float64) / 255.0
    out = t.copy()
    for c, enc in enumerate(encodings):
        if enc == "signed":
            out[..., c] = t[..., c] * 2.0 - 1.0
    return out


_SIGNED = "signed"
_UNSIGNED = "unsigned"
_ONE = "one"


def _jittered(digits: np.ndarray, bits: int, rng: np.random.Generator,
              margin: float = 0.0) -> np.ndarray:
    """Points in [0,1) from net digits, placed at random inside their finest cell,
    at least ``margin`` (a fraction of the cell) from its edges, so that 8-bit
    quantisation cannot move a point into the neighbouring stratum."""
    u = margin + (1.0 - 2.0 * margin) * rng.random(np.shape(digits))
    return (np.asarray(digits, dtype=np.float64) + u) / float(1 << bits)


def _bayer_order(n: int = TILE * TILE) -> list[tuple[int, int]]:
    """Tile pixels (row, col) in Bayer order: entry k is the pixel whose Bayer value is k."""
    where = {int(BAYER4[r, c]): (r, c) for r in range(TILE) for c in range(TILE)}
    return [where[k] for k in range(n)]


# --------------------------------------------------------------------------
# Crytek
# --------------------------------------------------------------------------

def _projective_spread(points: np.ndarray, iterations: int = 400, step: float = 0.01
                       ) -> np.ndarray:
    """Spread unit vectors as *lines* (v and -v are the same reflection plane):
    gradient descent on sum 1 / sin^2(angle between lines)."""
    p = points / np.linalg.norm(points, axis=1, keepdims=True)
    n = len(p)
    off = ~np.eye(n, dtype=bool)
    for _ in range(iterations):
        dots = p @ p.T
        s2 = np.maximum(1.0 - dots * dots, 1e-9)
        # d/dp_i of 1/s2_ij = 2 dot_ij / s2^2 * p_j ; descend
        coef = np.where(off, 2.0 * dots / (s2 * s2), 0.0)
        grad = coef @ p
        grad -= np.sum(grad * p, axis=1, keepdims=True) * p     # tangent part only
        scale = step / max(1e-12, float(np.max(np.linalg.norm(grad, axis=1))))
        p = p - scale * grad
        p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p


def line_angles(normals: np.ndarray) -> np.ndarray:
    """Pairwise angles (radians, in [0, pi/2]) between the lines of unit vectors."""
    d = np.clip(np.abs(normals @ normals.T), 0.0, 1.0)
    return np.arccos(d)


def crytek_planes(seed: int = SEEDS["crytek_planes"]) -> KernelTexture:
    """Crytek: 4x4 random unit vectors, the normals of the planes the regular
    kernel is reflected about (``reflect(kernel[i], plane)``, one fetch per
    fragment).

    A reflection does not change when its normal is negated, so the 16 normals
    are spread as lines: 16 equal-area points of a hemisphere, relaxed by
    repulsion of the lines, turned by a random rotation and given random signs.
    They are placed in farthest-first order at the Bayer positions of the tile,
    so every 2x2 block of pixels reflects about four well separated planes and
    the 4x4 box filter averages all 16.
    """
    rng = make_rng(seed)
    k = np.arange(16, dtype=np.float64)
    z = 1.0 - (k + 0.5) / 16.0
    rho = np.sqrt(1.0 - z * z)
    phi = k * math.pi * (3.0 - math.sqrt(5.0))
    normals = np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=-1)
    normals = _projective_spread(normals)
    normals = normals @ random_rotation(rng).T
    signs = np.where(rng.random(16) < 0.5, -1.0, 1.0)
    normals *= signs[:, None]
    # farthest-first traversal in the line metric
    angles = line_angles(normals)
    order = [0]
    while len(order) < 16:
        rest = [i for i in range(16) if i not in order]
        order.append(max(rest, key=lambda i: min(angles[i, j] for j in order)))
    values = np.zeros((TILE, TILE, 4))
    for rank, (r, c) in zip(order, _bayer_order()):
        values[r, c, :3] = normals[rank]
    values[..., 3] = 1.0
    return KernelTexture(
        "ssao_crytek_planes_4x4.png", "Crytek",
        "random reflection-plane normals, one per pixel of the 4x4 tile",
        values,
        (Channel("plane normal x", _SIGNED), Channel("plane normal y", _SIGNED),
         Channel("plane normal z", _SIGNED), Channel("unused (1)", _ONE)),
        seed)


def crytek_kernel() -> KernelTexture:
    """Crytek: the regular 32-point kernel of the unit ball (no randomness).

    Directions are the 32 spherical Fibonacci points (equal-area bands in z,
    golden-angle azimuths). Radii stratify the ball's *volume* (the estimate is
    a volume fraction): r = cbrt((k + 0.5) / 32), and the radius index k is
    the 5-bit reversal of the direction index, so near and far samples are not
    bunched in one band of directions. Radii lie in [0.25, 0.995].

    Stored as a unit direction (rgb) and the radius (a), which keeps short
    samples precise; sample = dir * a. Recommended use: the same 32 values as a
    ``const vec4[32]`` in the shader (``python -m tools.make_kernels
    --print-glsl crytek``): a regular kernel is the same for every fragment, so
    a texture would only add 32 fetches to a fetch-bound pass.
    """
    dirs = fibonacci_sphere(KERNEL_SAMPLES)
    k = bit_reverse(np.arange(KERNEL_SAMPLES), 5)
    radii = np.cbrt((k + 0.5) / KERNEL_SAMPLES)
    values = np.zeros((1, KERNEL_SAMPLES, 4))
    values[0, :, :3] = dirs
    values[0, :, 3] = radii
    return KernelTexture(
        "ssao_crytek_kernel_32x1.png", "Crytek",
        "the regular 32-sample ball kernel (unit direction, radius)", values,
        (Channel("direction x", _SIGNED), Channel("direction y", _SIGNED),
         Channel("direction z", _SIGNED), Channel("radius in (0, 1]", _UNSIGNED)),
        None, {"directions": dirs, "radii": radii})


# --------------------------------------------------------------------------
# HorizonBased
# --------------------------------------------------------------------------

def hbao_rotation_jitter(seed: int = SEEDS["hbao"]) -> KernelTexture:
    """HorizonBased: 4x4 of (cos a, sin a, jitter).

    The 4 marching directions of a pixel are a + q pi/2 (q = 0..3), so the
    rotation a is in [0, pi/2); the jitter in [0, 1) offsets the first
    ray-march step. The 16 (a / (pi/2), jitter) pairs are an Owen-scrambled
    (0, 4, 2)-net (the first 16 Sobol' points): each of the 16 rotation strata
    and each of the 16 jitter strata holds one pixel, and so does every 4x4,
    2x8 and 8x2 grid of the unit square. The pixel of rotation stratum k is the
    one with Bayer value k, so each 2x2 block of pixels turns by four angles a
    quarter of the range apart. Points stay 10% of a stratum away from its
    edges, so the 8-bit values keep the stratification.
    """
    rng = make_rng(seed)
    bits = 4
    n = np.arange(16)
    sx, sy = OwenScramble(rng, bits), OwenScramble(rng, bits)
    dx = sx(apply_matrix(sobol_matrix(0, bits), n))
    dy = sy(apply_matrix(sobol_matrix(1, bits), n))
    u = _jittered(dx, bits, rng, margin=0.1)
    jitter = _jittered(dy, bits, rng, margin=0.1)
    angle = u * (math.pi / 2.0)
    values = np.zeros((TILE, TILE, 4))
    for idx in range(16):
        r, c = _bayer_order()[int(dx[idx])]
        values[r, c] = (math.cos(angle[idx]), math.sin(angle[idx]), jitter[idx], 1.0)
    return KernelTexture(
        "ssao_hbao_rotation_jitter_4x4.png", "HorizonBased",
        "per-pixel rotation of the 4 directions (cos a, sin a) and ray-march jitter",
        values,
        (Channel("cos a, a in [0, pi/2)", _SIGNED), Channel("sin a", _SIGNED),
         Channel("jitter of the first step in [0, 1)", _UNSIGNED), Channel("unused (1)", _ONE)),
        seed)


# --------------------------------------------------------------------------
# CreaseShading
# --------------------------------------------------------------------------

def crease_strip(seed: int = SEEDS["crease"]) -> KernelTexture:
    """CreaseShading: a 32x1 strip of random rotations and offsets.

    The crease kernel itself is regular (24 samples of a stippled diamond; the
    seed's Table 1: no random fetch), so this strip is optional: it lets the
    shader turn (rg = cos t, sin t, t in [0, 2 pi)) and scale (b in [0, 1)) the
    diamond per fragment (index (x + 4 y) mod 32) or nudge each sample by
    (b - 0.5, a - 0.5) pixels (index = sample). (t / 2 pi, b) is an
    Owen-scrambled (0, 5, 2)-net in Sobol' order (any 8, 16 or 32 consecutive
    aligned entries are stratified); a is Latin-stratified by a random
    permutation.
    """
    rng = make_rng(seed)
    bits = 5
    n = np.arange(32)
    sx, sy = OwenScramble(rng, bits), OwenScramble(rng, bits)
    t = _jittered(sx(apply_matrix(sobol_matrix(0, bits), n)), bits, rng, margin=0.1)
    s = _jittered(sy(apply_matrix(sobol_matrix(1, bits), n)), bits, rng, margin=0.1)
    a = _jittered(permutation(rng, 32), bits, rng, margin=0.1)
    theta = 2.0 * math.pi * t
    values = np.zeros((1, 32, 4))
    values[0, :, 0] = np.cos(theta)
    values[0, :, 1] = np.sin(theta)
    values[0, :, 2] = s
    values[0, :, 3] = a
    return KernelTexture(
        "ssao_crease_random_32x1.png", "CreaseShading",
        "random rotations (cos, sin), scales and offsets for the crease kernel",
        values,
        (Channel("cos t, t in [0, 2 pi)", _SIGNED), Channel("sin t", _SIGNED),
         Channel("scale / x offset in [0, 1)", _UNSIGNED),
         Channel("y offset in [0, 1)", _UNSIGNED)),
        seed)


# --------------------------------------------------------------------------
# HemisphereMC
# --------------------------------------------------------------------------

#: The j-bits of a kernel's point i are p XOR F(i): column c of F (4 bits) is
#: added for bit c of i. :func:`search_hemisphere_f` finds it (the first F, in
#: increasing order of sum(F[c] << 4c), for which every kernel is a
#: (0, 5, 3)-net in (x, y, i / 32); 8 s); :func:`hemisphere_net_ok`
#: re-checks it.
HEMISPHERE_F = (0x3, 0x1, 0xC, 0x4, 0x2)
_HEMI_BITS = 9          # 512 = 32 samples x 16 kernels


def hemisphere_split_ok(f_columns: tuple[int, ...]) -> bool:
    """Whether splitting the 512 Sobol' points by ``f_columns`` makes every
    kernel, with w = i / 32, a (0, 5, 3)-net. Kernel p's point i is n = 16 i +
    (p ^ F(i)): an affine map of i's bits, so the kernel is the digital net of
    the Sobol' matrices times that map, shifted by p (which no net condition sees)."""
    cols = [col | (1 << (4 + c)) for c, col in enumerate(f_columns)]
    g0 = compose(sobol_matrix(0, _HEMI_BITS), cols)
    g1 = compose(sobol_matrix(1, _HEMI_BITS), cols)
    level = [1 << (4 - r) for r in range(5)]            # w = i / 32, first digit = top bit of i
    return is_zero_t_net([g0[:5], g1[:5], level], 5)


def search_hemisphere_f(start: int = 0) -> tuple[int, ...]:
    """The first F (from code ``start`` up) that :func:`hemisphere_split_ok` accepts."""
    for code in range(start, 1 << 20):
        f_columns = tuple((code >> (4 * c)) & 0xF for c in range(5))
        if hemisphere_split_ok(f_columns):
            return f_columns
    raise RuntimeError("no split of the Sobol' points makes (0, 5, 3)-nets")


def _f_of(i: np.ndarray) -> np.ndarray:
    out = np.zeros_like(i)
    for c, col in enumerate(HEMISPHERE_F):
        out ^= ((i >> c) & 1) * col
    return out


def hemisphere_net_indices() -> np.ndarray:
    """(16, 32): Sobol' index n of sample i of the kernel labelled p: 16 i + (p ^ F(i))."""
    i = np.arange(KERNEL_SAMPLES, dtype=np.int64)
    return np.stack([16 * i + (p ^ _f_of(i)) for p in range(16)])


def hemisphere_net_ok() -> bool:
    """Check the construction: each kernel's (x, y, i/32) is a (0, 5, 3)-net,
    each distance level's 16 points are a (0, 4, 2)-net, the union of all 512
    is a (0, 9, 2)-net."""
    kernel_ok = hemisphere_split_ok(HEMISPHERE_F)
    union_ok = is_zero_t_net([sobol_matrix(0, _HEMI_BITS), sobol_matrix(1, _HEMI_BITS)],
                             _HEMI_BITS)
    block = [sobol_matrix(d, _HEMI_BITS) for d in (0, 1)]
    level_ok = is_zero_t_net([[r & 0xF for r in m[:4]] for m in block], 4)
    return kernel_ok and union_ok and level_ok


def tile_labels() -> np.ndarray:
    """(4, 4): the kernel label p used by each tile pixel: the 4-bit reversal of
    its Bayer value, so that the four pixels of a 2x2 block differ in the two
    low bits of p and hence, at every sample index, take their four directions
    from a (0, 2, 2)-net: four different cos^2(theta) quarters and four
    different azimuth quadrants."""
    return bit_reverse(BAYER4, 4)


@dataclass
class HemisphereKernels:
    square: np.ndarray          # (16, 32, 2) points of [0,1)^2, row = tile index
    disk: np.ndarray            # (16, 32, 2) polar-mapped points of the unit disk
    directions: np.ndarray      # (16, 32, 3) Malley-lifted unit vectors, z >= 0


def hemisphere_points(seed: int = SEEDS["hemisphere"]) -> HemisphereKernels:
    rng = make_rng(seed)
    sx, sy = OwenScramble(rng, _HEMI_BITS), OwenScramble(rng, _HEMI_BITS)
    index = hemisphere_net_indices()
    labels = tile_labels().ravel()                  # tile index row*4+col -> label p
    n = index[labels]
    u = _jittered(sx(apply_matrix(sobol_matrix(0, _HEMI_BITS), n)), _HEMI_BITS, rng)
    v = _jittered(sy(apply_matrix(sobol_matrix(1, _HEMI_BITS), n)), _HEMI_BITS, rng)
    x, y = polar_disk(u, v)
    dirs = malley(x, y)
    return HemisphereKernels(np.stack([u, v], axis=-1), np.stack([x, y], axis=-1), dirs)


def hemisphere_kernels(seed: int = SEEDS["hemisphere"]) -> KernelTexture:
    """HemisphereMC: 16 interleaved kernels of 32 cosine-distributed directions.

    Tangent space, z = the normal; x = sample index i (the shader puts sample i
    at distance (i + 1) r / 32), y = tile index row * 4 + col.

    Unlike the seed's kernel (a sphere squashed into the hemisphere, uneven at
    the equator) the directions are exactly cosine-distributed by Malley's
    method: uniform points of the unit disk lifted to the hemisphere have pdf
    cos(theta) / pi. The disk points come from the 512 first Sobol' points
    (Owen-scrambled), mapped to the disk by r^2 = u, azimuth = 2 pi v (so
    elementary intervals are equal-area annular sectors: elevation bands
    times azimuth sectors), split into 16 kernels so that

    - each kernel, with the sample index as a third coordinate, is a
      (0, 5, 3)-net: its 32 directions fall in 32 different cos^2(theta)
      bands and are stratified in every band x sector split, and the near
      samples (small i) are as spread as the far ones;
    - the 16 directions used at one sample index (one per tile pixel) are a
      (0, 4, 2)-net, and all 512 a (0, 9, 2)-net: the 4x4 box filter averages
      a 512-direction stratified estimate;
    - the four pixels of each 2x2 block draw from four different quarters.

    z is at least 1/255 after encoding, so no direction decodes below the
    tangent plane.
    """
    pts = hemisphere_points(seed)
    values = np.zeros((16, KERNEL_SAMPLES, 4))
    values[..., :3] = pts.directions
    # keep every encoded z at byte >= 128 (decodes to >= +0.0039)
    values[..., 2] = np.maximum(values[..., 2], 1.0 / 255.0)
    values[..., 3] = 1.0
    return KernelTexture(
        "ssao_hemisphere_kernels_32x16.png", "HemisphereMC",
        "16 interleaved 32-direction cosine-weighted hemisphere kernels", values,
        (Channel("direction x (tangent)", _SIGNED), Channel("direction y (bitangent)", _SIGNED),
         Channel("direction z (normal), >= 0", _SIGNED), Channel("unused (1)", _ONE)),
        seed, {"points": pts})


# --------------------------------------------------------------------------
# Volumetric
# --------------------------------------------------------------------------

def tile_blocks() -> tuple[tuple[int, ...], ...]:
    """The tile indices (row * 4 + col) of each aligned 2x2 block of the tile."""
    return tuple(tuple((2 * br + dr) * TILE + 2 * bc + dc for dr in (0, 1) for dc in (0, 1))
                 for br in (0, 1) for bc in (0, 1))


@dataclass
class VolumetricKernels:
    points: np.ndarray          # (16, 32, 2) disk samples, row = tile index
    areas: np.ndarray           # (16, 32) Voronoi cell area fractions (each row sums to 1)
    uniform: list[np.ndarray]   # the uniform samples of each kernel


def volumetric_points(seed: int = SEEDS["volumetric"],
                      init: np.ndarray | None = None) -> VolumetricKernels:
    rng = make_rng(seed)
    uniform = [uniform_disk(rng, VOLUMETRIC_UNIFORM) for _ in range(16)]
    if init is None:
        init = hemisphere_points().disk
    levels = (Grouping(tile_blocks(), 0.5), Grouping((tuple(range(16)),), 1.0))
    pts = multiclass_lloyd(uniform, init, levels, iterations=40, tol=1e-6)
    areas = np.stack([cell_area_fractions(p) for p in pts])
    return VolumetricKernels(pts, areas, uniform)


def volumetric_disks(seed: int = SEEDS["volumetric"]) -> KernelTexture:
    """Volumetric: 16 interleaved kernels of 32 samples of the unit disk.

    The seed's method (its Figure 1): many uniform samples of the disk (10240
    per kernel) are clustered by k-means (Lloyd's iteration) and the centroids
    are the samples, a Poisson-disk like set. Kernels made one by one that way
    are good alone but their union is no better than random, so all 16 are
    relaxed together (multi-class Lloyd): each point moves towards the
    mass-weighted mean of its centroids in its own kernel's Voronoi diagram,
    in its 2x2 block's (128 points) and in the whole tile's (512). The start
    is the stratified HemisphereMC disk points.

    rg = (x, y) on the unit disk, b = the half chord sqrt(1 - x^2 - y^2) of the
    unit sphere over the sample (the line integral's full length is 2 b), a =
    the sample's weight: 32 * (its Voronoi cell's share of the disk) / 2, so
    the shader's weight is 2 a (mean 1); cells are exact (the disk clipped by
    the bisectors), not counted.
    """
    vol = volumetric_points(seed)
    x, y = vol.points[..., 0], vol.points[..., 1]
    values = np.zeros((16, KERNEL_SAMPLES, 4))
    values[..., 0] = x
    values[..., 1] = y
    values[..., 2] = np.sqrt(np.maximum(0.0, 1.0 - x * x - y * y))
    values[..., 3] = np.clip(vol.areas * KERNEL_SAMPLES / 2.0, 0.0, 1.0)
    return KernelTexture(
        "ssao_volumetric_disk_32x16.png", "Volumetric",
        "16 interleaved 32-sample k-means disk kernels with half chords and weights", values,
        (Channel("x on the unit disk", _SIGNED), Channel("y on the unit disk", _SIGNED),
         Channel("half chord sqrt(1 - x^2 - y^2)", _UNSIGNED),
         Channel("weight / 2 = 16 * cell area fraction", _UNSIGNED)),
        seed, {"kernels": vol})


#: Every texture the tool writes, in the order of the README.
BUILDERS = (crytek_planes, crytek_kernel, hbao_rotation_jitter, crease_strip,
            hemisphere_kernels, volumetric_disks)


def all_textures() -> list[KernelTexture]:
    return [build() for build in BUILDERS]

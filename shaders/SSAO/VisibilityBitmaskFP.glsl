#version 330 core
// SSAO/VisibilityBitmask_fp: the visibility bitmask of Therrien, Levesque
// and Gilet (2023) on GTAO's slices, with a constant thickness; the
// estimator, its sampling and guards are in VisibilityBitmask.glsl.
// Guards: VisibilityBitmask.glsl's (background and invalid radius -> 1,
// samples beyond r, off screen or below the tangent plane hide nothing,
// counts and thickness clamped, output NaN -> 1 and clamped to [0, 1]).

#include "VisibilityBitmask.glsl"

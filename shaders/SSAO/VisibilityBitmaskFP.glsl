#version 400 core
// SSAO/VisibilityBitmask_fp: the visibility bitmask of Therrien, Levesque
// and Gilet (2023) on GTAO's slices, with a constant thickness; the
// estimator, its sampling and guards are in VisibilityBitmask.glsl.
// GLSL 4.00 for bitCount (Mesa's llvmpipe has 4.50).

#include "VisibilityBitmask.glsl"

#version 330 core
// SSAO/VisibilityBitmaskBackFaces_fp: the visibility bitmask with the
// thickness measured per pixel: sBackDepth holds the view depth of the
// nearest back face (SSAO/VisibilityBitmaskBackFaces' render_scene of back
// faces, material scheme BackFaceDepth). VisibilityBitmask.glsl has the
// estimator and guards; where no back face lies behind a sample's front
// face (open meshes, single-sided walls), the constant cThickness holds;
// every segment hides only its part within r (VisibilityBitmask.glsl).
// Guards: VisibilityBitmask.glsl's, and a back depth that is background,
// NaN or not behind its front face is not used (the constant holds).

#define SSAO_BACKFACE_DEPTH 1
uniform sampler2D sBackDepth;        // view depth of the nearest back face, 0 = none

#include "VisibilityBitmask.glsl"

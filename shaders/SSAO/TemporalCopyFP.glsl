#version 330 core
// SSAO/Post/Temporal/Copy_fp: SSAO/Post/Temporal's copy of its accumulation
// (A, N, view depth, W) into the history it reads next frame: a texture
// cannot be read and written by one pass, and OGRE's scripts have no
// ping-pong (OGRE's Motion Blur copies its sum back the same way).
//
// What it computes: the source texel at this pixel, unchanged (NEAREST at
// the pixel centre). Guards: none needed; the accumulation pass guards
// every value it writes.
//
// The pragma says so to this framework's render graph, which then leaves the
// pass out and hands the accumulation's texture to the history at frame end
// (copy elision, docs/architecture.md); OGRE ignores it and runs the copy.
#pragma compositor copy sSource

uniform sampler2D sSource;
uniform vec4 cViewportSize;          // viewport_size (w, h, 1/w, 1/h)

out vec4 fragColour;

void main()
{
    fragColour = textureLod(sSource, gl_FragCoord.xy * cViewportSize.zw, 0.0);
}

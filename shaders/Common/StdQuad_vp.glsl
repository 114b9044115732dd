#version 330 core
// GL's convention (v = 0 at the bottom row of render targets; see
// compositor.gl.convention.uses_ogre_convention): this project's own quads.
#pragma compositor_convention(gl)
// Ogre/Compositor/StdQuad_vp: the vertex stage of every full-screen pass.
//
// The executor draws one triangle covering the viewport (see
// compositor/gl/geometry.py): `vertex` is already in clip space (xy -1..1 over
// the viewport), `uv0` is 0..1 over the viewport with y up, which is how
// compositor textures are stored, so texture(t, oUv0) reads the texel under
// the fragment. worldViewProj is the identity for a quad, as in OGRE; it is
// kept so that materials written for OGRE's StdQuad_vp, which set it, work.

uniform mat4 worldViewProj;

in vec4 vertex;
in vec2 uv0;

out vec2 oUv0;

void main()
{
    gl_Position = worldViewProj * vertex;
    oUv0 = uv0;
}

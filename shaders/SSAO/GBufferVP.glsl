#version 330 core
// SSAO/GBuffer_vp: the geometry pass of the SSAO sample's G-buffer.
//
// Transforms each vertex to clip space and hands the fragment shader the
// view-space position and normal; everything the techniques need is derived
// from those two per fragment (see GBufferFP.glsl for the encoding).
//
// The normal goes through the inverse transpose of the world-view matrix so
// that non-uniform scales keep it perpendicular to the surface; it is not
// normalised here (interpolation denormalises it anyway, the fragment shader
// renormalises with guards).

in vec4 vertex;
in vec3 normal;

uniform mat4 cWorldViewProj;         // worldviewproj_matrix
uniform mat4 cWorldView;             // worldview_matrix
uniform mat4 cInvTransWorldView;     // inverse_transpose_worldview_matrix

out vec3 oViewPos;
out vec3 oViewNormal;

void main()
{
    gl_Position = cWorldViewProj * vertex;
    oViewPos = (cWorldView * vertex).xyz;
    oViewNormal = mat3(cInvTransWorldView) * normal;
}

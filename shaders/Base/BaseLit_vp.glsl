#version 330 core
// Base/Lit_vp: BaseWhite, the material of meshes that name none: ambient
// plus one light, Lambert, on a white surface, lit per vertex as OGRE's
// run-time shader system lights OGRE's own BaseWhite (its default
// per-vertex lighting).
//
// The "lit scene" that SSAO/Post/Modulate darkens. Meshes are in world
// space; the lighting happens in view space, from the auto constants the
// executor fills from the scene's light: lightPosition =
// light_position_view_space (for a directional light: the direction towards
// the light, w = 0; for a point light: its position, w = 1). On a flat face
// under a directional light this is what lighting per fragment gives (the
// normal, the light direction and so the Lambert term are the same at every
// point of the face); on a curved one it is Gouraud shading, as OGRE's.
// Lighting per vertex measured 0.71x the plain frame of lighting per
// fragment on the Cornell box (tools/bench_plain.py, README "Real scenes").
//
// Normals are turned towards the viewer: a mesh whose winding disagrees with
// its normals is drawn with both faces (compositor/gl/scenedraws.py). A zero
// or non-finite normal is lit as facing the viewer: a vertex has no face
// normal to fall back to.

#include "VertexLambert.glsl"

uniform mat4 worldViewProj;           // worldviewproj_matrix
uniform mat4 worldView;               // worldview_matrix
uniform mat4 invTransWorldView;       // inverse_transpose_worldview_matrix
uniform vec4 ambientLight;            // ambient_light_colour
uniform vec4 lightDiffuse;            // light_diffuse_colour 0
uniform vec4 lightPosition;           // light_position_view_space 0
uniform vec4 surfaceAmbient;          // surface_ambient_colour
uniform vec4 surfaceDiffuse;          // surface_diffuse_colour

in vec4 vertex;
in vec3 normal;

out vec4 oColour;

void main()
{
    gl_Position = worldViewProj * vertex;
    float lambert = vertexLambert(vertex, normal, worldView, invTransWorldView,
                                   lightPosition);

    oColour = vec4(ambientLight.rgb * surfaceAmbient.rgb
                   + lightDiffuse.rgb * surfaceDiffuse.rgb * lambert, surfaceDiffuse.a);
}

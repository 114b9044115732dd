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
    vec3 p = (worldView * vertex).xyz;
    float pp = dot(p, p);
    vec3 toEye = pp > 0.0 ? -p * inversesqrt(pp) : vec3(0.0, 0.0, 1.0);

    vec3 n = mat3(invTransWorldView) * normal;
    float nn = dot(n, n);
    n = (nn > 0.0 && !isinf(nn)) ? n * inversesqrt(nn) : toEye;   // NaN fails nn > 0
    n = dot(n, toEye) < 0.0 ? -n : n;

    vec3 l = lightPosition.xyz - p * lightPosition.w;
    float ll = dot(l, l);
    l = ll > 0.0 ? l * inversesqrt(ll) : vec3(0.0, 0.0, 1.0);
    float lambert = max(dot(n, l), 0.0);

    oColour = vec4(ambientLight.rgb * surfaceAmbient.rgb
                   + lightDiffuse.rgb * surfaceDiffuse.rgb * lambert, surfaceDiffuse.a);
}

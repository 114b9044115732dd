#version 330 core
// The vertex stage OGRE's GL3+ render system generates (through its run-time
// shader system) for a material pass without programs. One template; the
// pass's fixed-function state picks what it does through #defines made by
// compositor/ffp (FFP_VIEW_SPACE, FFP_VERTEX_COLOUR, FFP_UNITS, ...), so each
// combination of states is one program, compiled once.
//
// As OGRE's RTSS: positions through worldviewproj_matrix; view-space position
// and normal (normalised per vertex, the interpolated normal is not
// renormalised for the G-buffer) for per-pixel lighting and the G-buffer.

uniform mat4 ffpWorldViewProj;          // worldviewproj_matrix
#ifdef FFP_VIEW_SPACE
uniform mat4 ffpWorldView;              // worldview_matrix
uniform mat4 ffpNormalMatrix;           // inverse_transpose_worldview_matrix
#endif

in vec4 vertex;
#if defined(FFP_VIEW_SPACE) || defined(FFP_ENV_SPHERE)
in vec3 normal;
#endif
#ifdef FFP_VIEW_SPACE
out vec3 ffpViewPos;
out vec3 ffpViewNormal;
#endif
#ifdef FFP_VERTEX_COLOUR
in vec4 colour;
out vec4 ffpColour;
#endif

// Texture coordinates: unit k reads FFP_UVk (its tex_coord_set, or a
// generated environment map coordinate), moved by its texture matrix
// (scroll, scale, rotate), given as its two rows.
#if FFP_UV_SETS > 0
in vec4 uv0;
#endif
#if FFP_UV_SETS > 1
in vec4 uv1;
#endif
#if FFP_UV_SETS > 2
in vec4 uv2;
#endif
#if FFP_UV_SETS > 3
in vec4 uv3;
#endif

#define FFP_UNIT_UV(k, st) ffpUV##k = vec2(dot(ffpTexMatU##k, vec4(st, 0.0, 1.0)), dot(ffpTexMatV##k, vec4(st, 0.0, 1.0)));

#ifdef FFP_ENV_SPHERE
// env_map spherical, as OGRE's RTSS generates it per vertex: the eye ray
// reflected about the normal, both in view space (the eye ray normalised as
// a 4-vector with w = 1, as OGRE's FFP_GenerateTexCoord_EnvMap_Sphere does).
uniform mat4 ffpWorld;                  // world_matrix
uniform mat4 ffpView;                   // view_matrix
uniform mat4 ffpWorldViewIT;            // inverse_transpose_worldview_matrix

vec2 ffpSphereMap()
{
    vec3 n = normalize((ffpWorldViewIT * vec4(normal, 0.0)).xyz);
    vec3 eye = normalize(ffpView * ffpWorld * vertex).xyz;
    vec3 r = reflect(eye, n);
    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    return vec2(0.5 + r.x / m, 0.5 - r.y / m);
}
#endif

#if FFP_UNITS > 0
uniform vec4 ffpTexMatU0;
uniform vec4 ffpTexMatV0;
out vec2 ffpUV0;
#endif
#if FFP_UNITS > 1
uniform vec4 ffpTexMatU1;
uniform vec4 ffpTexMatV1;
out vec2 ffpUV1;
#endif
#if FFP_UNITS > 2
uniform vec4 ffpTexMatU2;
uniform vec4 ffpTexMatV2;
out vec2 ffpUV2;
#endif
#if FFP_UNITS > 3
uniform vec4 ffpTexMatU3;
uniform vec4 ffpTexMatV3;
out vec2 ffpUV3;
#endif

void main()
{
    gl_Position = ffpWorldViewProj * vertex;
#ifdef FFP_VIEW_SPACE
    ffpViewPos = (ffpWorldView * vertex).xyz;
    ffpViewNormal = normalize(mat3(ffpNormalMatrix) * normal);
#endif
#ifdef FFP_VERTEX_COLOUR
    ffpColour = colour;
#endif
#if FFP_UNITS > 0
    FFP_UNIT_UV(0, FFP_UV0)
#endif
#if FFP_UNITS > 1
    FFP_UNIT_UV(1, FFP_UV1)
#endif
#if FFP_UNITS > 2
    FFP_UNIT_UV(2, FFP_UV2)
#endif
#if FFP_UNITS > 3
    FFP_UNIT_UV(3, FFP_UV3)
#endif
}

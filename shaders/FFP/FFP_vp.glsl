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
#if defined(FFP_VIEW_SPACE) || defined(FFP_ENV_SPHERE) || defined(FFP_ENV_CUBE)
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
// (scroll, scale, rotate), whose two rows FFP_TEXMAT_Uk/Vk are constants of
// the pass (defines, not uniforms: they are not parameters a user sets).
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

#define FFP_UNIT_UV(k, st) ffpUV##k = vec3(dot(FFP_TEXMAT_U##k, vec4(st, 0.0, 1.0)), dot(FFP_TEXMAT_V##k, vec4(st, 0.0, 1.0)), 0.0);

#ifdef FFP_TEXANIM
// scroll_anim / rotate_anim: OGRE's TextureUnitState composes scale (about
// the centre), scroll and rotation (about the centre); its controllers set
// the scroll to speed x time and the rotation to turns x time, each wrapped
// to one period (fmod, keeping the sign).
uniform float ffpTime;                  // time
vec2 ffpAnimated(vec2 st, vec4 scaleScroll, vec4 rotation)
{
    vec2 scroll = scaleScroll.zw;
    if (rotation.y != 0.0 || rotation.z != 0.0) {
        vec2 x = ffpTime * rotation.yz;
        scroll = x - trunc(x);
    }
    float angle = rotation.x;
    if (rotation.w != 0.0) {
        float x = ffpTime * rotation.w;
        angle = 6.283185307 * (x - trunc(x));
    }
    vec2 p = (st - 0.5) * scaleScroll.xy + 0.5 + scroll - 0.5;
    float c = cos(angle), s = sin(angle);
    return vec2(c * p.x - s * p.y, s * p.x + c * p.y) + 0.5;
}
#endif

#ifdef FFP_ENV_CUBE
// env_map cubic_reflection: the eye ray reflected about the normal, turned
// into world space, with z negated (OGRE's cube maps are left-handed: what
// its RTSS's FFP_GenerateTexCoord_EnvMap_Reflect works out to).
uniform mat4 ffpWorldCube;              // world_matrix
uniform mat4 ffpViewCube;               // view_matrix
uniform mat4 ffpWorldITCube;            // inverse_transpose_world_matrix

vec3 ffpCubeReflect()
{
    vec3 n = mat3(ffpViewCube) * (mat3(ffpWorldITCube) * normal);
    vec3 eye = normalize((ffpViewCube * ffpWorldCube * vertex).xyz);
    vec3 r = transpose(mat3(ffpViewCube)) * reflect(eye, n);
    return vec3(r.xy, -r.z);
}
#endif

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
out vec3 ffpUV0;
#endif
#if FFP_UNITS > 1
out vec3 ffpUV1;
#endif
#if FFP_UNITS > 2
out vec3 ffpUV2;
#endif
#if FFP_UNITS > 3
out vec3 ffpUV3;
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
#if defined(FFP_CUBE0)
    ffpUV0 = FFP_UV0;
#elif defined(FFP_TEXANIM0)
    ffpUV0 = vec3(ffpAnimated(FFP_UV0, FFP_TEXSCALESCROLL0, FFP_TEXROTATION0), 0.0);
#else
    FFP_UNIT_UV(0, FFP_UV0)
#endif
#endif
#if FFP_UNITS > 1
#if defined(FFP_CUBE1)
    ffpUV1 = FFP_UV1;
#elif defined(FFP_TEXANIM1)
    ffpUV1 = vec3(ffpAnimated(FFP_UV1, FFP_TEXSCALESCROLL1, FFP_TEXROTATION1), 0.0);
#else
    FFP_UNIT_UV(1, FFP_UV1)
#endif
#endif
#if FFP_UNITS > 2
#if defined(FFP_CUBE2)
    ffpUV2 = FFP_UV2;
#elif defined(FFP_TEXANIM2)
    ffpUV2 = vec3(ffpAnimated(FFP_UV2, FFP_TEXSCALESCROLL2, FFP_TEXROTATION2), 0.0);
#else
    FFP_UNIT_UV(2, FFP_UV2)
#endif
#endif
#if FFP_UNITS > 3
#if defined(FFP_CUBE3)
    ffpUV3 = FFP_UV3;
#elif defined(FFP_TEXANIM3)
    ffpUV3 = vec3(ffpAnimated(FFP_UV3, FFP_TEXSCALESCROLL3, FFP_TEXROTATION3), 0.0);
#else
    FFP_UNIT_UV(3, FFP_UV3)
#endif
#endif
}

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
#if defined(FFP_VIEW_SPACE) || defined(FFP_ENV_SPHERE) || defined(FFP_ENV_CUBE) || defined(FFP_ENV_NORMAL)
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

// A unit's coordinate FFP_UVk is three components (1D and 2D units use
// the first one or two); the texture matrix moves (u, v), as OGRE's
// FFP_TransformTexCoord does with its third row and column the identity's.
#define FFP_UNIT_UV(k, st) ffpUV##k = vec3(dot(FFP_TEXMAT_U##k, vec4(st.xy, 0.0, 1.0)), dot(FFP_TEXMAT_V##k, vec4(st.xy, 0.0, 1.0)), st.z);

#ifdef FFP_TEXANIM
// scroll_anim, rotate_anim and wave_xform, as OGRE's controllers drive a
// TextureUnitState: the scroll animator sets a scroll of wrap(-speed x t)
// (OGRE negates the speed: moving the coordinates moves the image the other
// way), the rotator an angle of 2 pi wrap(-turns x t), each only when its
// speed is not 0; then each wave sets its transform's value to
// base + amplitude (wave(wrap(phase + frequency x t)) + 1) / 2 (OGRE's
// WaveformControllerFunction: the wave's -1..1 mapped to 0..1), a rotation
// in turns. The matrix is then TextureUnitState::recalcTextureMatrix's:
// scale by 1 / scale about the centre, scroll, rotate about the centre.
// scaleScroll = (scale u, v, scroll u, v) as written; speed = (scroll speed
// u, v, rotation speed in turns, rotation in radians); waves: four columns
// (transform, waveform, base, frequency) and (phase, amplitude, -, -), an
// unused one with transform -1 (codes shared with compositor/ffp).
uniform float ffpTime;                  // time

float ffpWrap(float x)
{
    return x - floor(x);
}

float ffpWaveform(float form, float x)
{
    if (form == 0.0) return sin(6.283185307 * x);                    // sine
    if (form == 1.0)                                                  // triangle
        return x < 0.25 ? x * 4.0 : (x < 0.75 ? 1.0 - (x - 0.25) * 4.0
                                              : (x - 0.75) * 4.0 - 1.0);
    if (form == 2.0) return x <= 0.5 ? 1.0 : -1.0;                   // square
    if (form == 3.0) return x * 2.0 - 1.0;                           // sawtooth
    return 1.0 - x * 2.0;                                             // inverse sawtooth
}

vec2 ffpAnimated(vec2 st, vec4 scaleScroll, vec4 speed, mat4 wavesA, mat4 wavesB)
{
    vec2 scale = scaleScroll.xy;
    vec2 scroll = scaleScroll.zw;
    float angle = speed.w;
    if (speed.x != 0.0) scroll.x = ffpWrap(-speed.x * ffpTime);
    if (speed.y != 0.0) scroll.y = ffpWrap(-speed.y * ffpTime);
    if (speed.z != 0.0) angle = 6.283185307 * ffpWrap(-speed.z * ffpTime);
    for (int j = 0; j < 4; ++j) {
        vec4 a = wavesA[j];
        if (a.x < 0.0)
            break;
        vec4 b = wavesB[j];
        float v = a.z + (ffpWaveform(a.y, ffpWrap(b.x + a.w * ffpTime)) + 1.0) * 0.5 * b.y;
        if (a.x == 0.0) scroll.x = v;
        else if (a.x == 1.0) scroll.y = v;
        else if (a.x == 2.0) scale.x = v;
        else if (a.x == 3.0) scale.y = v;
        else angle = 6.283185307 * v;
    }
    // a scale of 0 (a wave through it) would divide by 0 in OGRE: kept 1
    vec2 inv = vec2(scale.x != 0.0 ? 1.0 / scale.x : 1.0, scale.y != 0.0 ? 1.0 / scale.y : 1.0);
    vec2 p = (st - 0.5) * inv + scroll;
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

#ifdef FFP_ENV_NORMAL
// env_map cubic_normal, as OGRE 1.12's FFP_GenerateTexCoord_EnvMap_Normal is
// called by its RTSS: the normal through the inverse transpose world-view
// matrix and then the view matrix again.
uniform mat4 ffpViewNormalEnv;          // view_matrix
uniform mat4 ffpWorldViewITNormalEnv;   // inverse_transpose_worldview_matrix

vec3 ffpCubeNormal()
{
    return mat3(ffpViewNormalEnv) * (mat3(ffpWorldViewITNormalEnv) * normal);
}
#endif

#ifdef FFP_FOG_SCENE
uniform vec4 ffpFogParams;              // fog_params
#ifdef COMPOSITOR_FOG_MODE
#define FFP_FOG_MODE COMPOSITOR_FOG_MODE
#define FFP_FOG_PARAMS ffpFogParams
#endif
#endif
#if defined(FFP_FOG_MODE) && FFP_FOG_MODE > 0
// Fog per vertex, as OGRE 1.12's FFPLib_Fog: the distance is |clip w| (the
// view depth); params = (density, start, end, 1 / (end - start)); the factor
// (1: no fog) is clamped to [0, 1] and interpolated.
out float ffpFogFactor;

float ffpFog(float w, vec4 params)
{
    float d = abs(w);
#if FFP_FOG_MODE == 1
    return clamp((params.z - d) * params.w, 0.0, 1.0);
#elif FFP_FOG_MODE == 2
    return clamp(1.0 / exp(d * params.x), 0.0, 1.0);
#else
    return clamp(1.0 / exp(d * params.x * d * params.x), 0.0, 1.0);
#endif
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
#if defined(FFP_FOG_MODE) && FFP_FOG_MODE > 0
    ffpFogFactor = ffpFog(gl_Position.w, FFP_FOG_PARAMS);
#endif
#if FFP_UNITS > 0
#if defined(FFP_CUBE0)
    ffpUV0 = FFP_UV0;
#elif defined(FFP_TEXANIM0)
    ffpUV0 = vec3(ffpAnimated(FFP_UV0.xy, FFP_TEXSTATIC0, FFP_TEXSPEED0, FFP_TEXWAVE_A0,
                               FFP_TEXWAVE_B0), FFP_UV0.z);
#else
    FFP_UNIT_UV(0, FFP_UV0)
#endif
#endif
#if FFP_UNITS > 1
#if defined(FFP_CUBE1)
    ffpUV1 = FFP_UV1;
#elif defined(FFP_TEXANIM1)
    ffpUV1 = vec3(ffpAnimated(FFP_UV1.xy, FFP_TEXSTATIC1, FFP_TEXSPEED1, FFP_TEXWAVE_A1,
                               FFP_TEXWAVE_B1), FFP_UV1.z);
#else
    FFP_UNIT_UV(1, FFP_UV1)
#endif
#endif
#if FFP_UNITS > 2
#if defined(FFP_CUBE2)
    ffpUV2 = FFP_UV2;
#elif defined(FFP_TEXANIM2)
    ffpUV2 = vec3(ffpAnimated(FFP_UV2.xy, FFP_TEXSTATIC2, FFP_TEXSPEED2, FFP_TEXWAVE_A2,
                               FFP_TEXWAVE_B2), FFP_UV2.z);
#else
    FFP_UNIT_UV(2, FFP_UV2)
#endif
#endif
#if FFP_UNITS > 3
#if defined(FFP_CUBE3)
    ffpUV3 = FFP_UV3;
#elif defined(FFP_TEXANIM3)
    ffpUV3 = vec3(ffpAnimated(FFP_UV3.xy, FFP_TEXSTATIC3, FFP_TEXSPEED3, FFP_TEXWAVE_A3,
                               FFP_TEXWAVE_B3), FFP_UV3.z);
#else
    FFP_UNIT_UV(3, FFP_UV3)
#endif
#endif
}

#version 330 core
// The fragment stage OGRE's GL3+ render system generates (through its
// run-time shader system) for a material pass without programs; see
// FFP_vp.glsl and compositor/ffp for the #defines.
//
// As OGRE 1.12's RTSS draws it, in this order:
// 1. the colour a pass starts from: with lighting, per-pixel lighting of the
//    scene's light (ambient light x ambient + emissive, plus light diffuse x
//    diffuse x N.L, clamped to [0, 1]; Blinn-Phong specular kept apart and
//    added after texturing); without lighting, white (or the vertex colour);
// 2. each texture unit combines its texel with that colour (colour_op,
//    colour_op_ex, alpha_op_ex);
// 3. fog (fog_override, or the scene's) blends towards the fog colour;
// 4. alpha_rejection discards;
// 5. a G-buffer pass (rtshader_system lighting_stage gbuffer) writes its
//    layouts instead of the colour.

#ifdef FFP_VIEW_SPACE
in vec3 ffpViewPos;
in vec3 ffpViewNormal;
#endif
#ifdef FFP_VERTEX_COLOUR
in vec4 ffpColour;
#endif

#ifdef FFP_LIGHTING
uniform vec4 ffpAmbientLight;           // ambient_light_colour
uniform vec4 ffpSurfaceAmbient;         // surface_ambient_colour
uniform vec4 ffpSurfaceDiffuse;         // surface_diffuse_colour
uniform vec4 ffpSurfaceEmissive;        // surface_emissive_colour
uniform vec4 ffpLightDiffuse;           // light_diffuse_colour 0
uniform vec4 ffpLightPosition;          // light_position_view_space 0
uniform vec4 ffpLightAttenuation;       // light_attenuation 0
#ifdef FFP_SPECULAR
uniform vec4 ffpSurfaceSpecular;        // surface_specular_colour
uniform float ffpShininess;             // surface_shininess
uniform vec4 ffpLightSpecular;          // light_specular_colour 0
#endif
#endif
#if FFP_GBUFFER > 0 && (FFP_GBUFFER_0 == 5 || FFP_GBUFFER_1 == 5)
uniform vec4 ffpGBufferDiffuse;         // surface_diffuse_colour
uniform float ffpGBufferShininess;      // surface_shininess
#endif
#if FFP_GBUFFER > 0 && (FFP_GBUFFER_0 == 4 || FFP_GBUFFER_1 == 4)
uniform float ffpFarClip;               // far_clip_distance
#endif

// Vertex colour tracking (ambient/diffuse/specular/emissive vertexcolour).
#if defined(FFP_TRACK_AMBIENT) && defined(FFP_VERTEX_COLOUR)
#define FFP_AMBIENT ffpColour
#else
#define FFP_AMBIENT ffpSurfaceAmbient
#endif
#if defined(FFP_TRACK_DIFFUSE) && defined(FFP_VERTEX_COLOUR)
#define FFP_DIFFUSE ffpColour
#else
#define FFP_DIFFUSE ffpSurfaceDiffuse
#endif
#if defined(FFP_TRACK_SPECULAR) && defined(FFP_VERTEX_COLOUR)
#define FFP_SPECULAR_COLOUR ffpColour
#else
#define FFP_SPECULAR_COLOUR ffpSurfaceSpecular
#endif
#if defined(FFP_TRACK_EMISSIVE) && defined(FFP_VERTEX_COLOUR)
#define FFP_EMISSIVE ffpColour
#else
#define FFP_EMISSIVE ffpSurfaceEmissive
#endif

// Blend operations and sources of colour_op_ex / alpha_op_ex (codes shared
// with compositor/ffp/state.py).
#define OP_SOURCE1 0
#define OP_SOURCE2 1
#define OP_MODULATE 2
#define OP_MODULATE_X2 3
#define OP_MODULATE_X4 4
#define OP_ADD 5
#define OP_ADD_SIGNED 6
#define OP_ADD_SMOOTH 7
#define OP_SUBTRACT 8
#define OP_BLEND_DIFFUSE_ALPHA 9
#define OP_BLEND_TEXTURE_ALPHA 10
#define OP_BLEND_CURRENT_ALPHA 11
#define OP_BLEND_MANUAL 12
#define OP_DOTPRODUCT 13
#define OP_BLEND_DIFFUSE_COLOUR 14

vec4 ffpBlend(int op, vec4 a, vec4 b, float factor, vec4 texel, vec4 current, vec4 diffuse)
{
    if (op == OP_SOURCE1) return a;
    if (op == OP_SOURCE2) return b;
    if (op == OP_MODULATE) return a * b;
    if (op == OP_MODULATE_X2) return a * b * 2.0;
    if (op == OP_MODULATE_X4) return a * b * 4.0;
    if (op == OP_ADD) return a + b;
    if (op == OP_ADD_SIGNED) return a + b - 0.5;
    if (op == OP_ADD_SMOOTH) return a + b - a * b;
    if (op == OP_SUBTRACT) return a - b;
    if (op == OP_BLEND_DIFFUSE_ALPHA) return mix(b, a, diffuse.a);
    if (op == OP_BLEND_TEXTURE_ALPHA) return mix(b, a, texel.a);
    if (op == OP_BLEND_CURRENT_ALPHA) return mix(b, a, current.a);
    if (op == OP_BLEND_MANUAL) return mix(b, a, factor);
    if (op == OP_DOTPRODUCT) return vec4(dot(a.rgb, b.rgb));
    return mix(b, a, diffuse);                  // OP_BLEND_DIFFUSE_COLOUR
}

#define SRC_CURRENT 0
#define SRC_TEXTURE 1
#define SRC_DIFFUSE 2
#define SRC_SPECULAR 3
#define SRC_MANUAL 4

vec4 ffpSource(int src, vec4 texel, vec4 current, vec4 diffuse, vec4 specular, vec4 manual)
{
    if (src == SRC_TEXTURE) return texel;
    if (src == SRC_DIFFUSE) return diffuse;
    if (src == SRC_SPECULAR) return specular;
    if (src == SRC_MANUAL) return manual;
    return current;
}

// One texture unit: FFP_OPk = (colour op, source 1, source 2, alpha op,
// alpha source 1, alpha source 2); its manual colours and factors
// (colour_op_ex ... src_manual) are the constants FFP_MANUAL1_k, FFP_MANUAL2_k
// and FFP_FACTORk (colour, alpha), as OGRE's RTSS writes them into its code.
#define FFP_APPLY_UNIT(k, lookup) { vec4 t = lookup(ffpTex##k, ffpUV##k); current = ffpStage(FFP_OP##k, t, current, diffuse, specular, FFP_MANUAL1_##k, FFP_MANUAL2_##k, FFP_FACTOR##k.xy); }

// 1D units read u of their coordinate (a 1D image is a 2D texture of one
// row here: its first, as OGRE's 1D texture of it), 2D units (u, v); 3D and
// cube units all three.
vec4 ffpLookup1D(sampler2D s, vec3 uv)
{
    return texture(s, vec2(uv.x, 0.5 / float(textureSize(s, 0).y)));
}

vec4 ffpLookup2D(sampler2D s, vec3 uv)
{
    return texture(s, uv.xy);
}

vec4 ffpLookup3D(sampler3D s, vec3 uv)
{
    return texture(s, uv);
}

// A unit whose operations use nothing of its texel has no sampler.
#define ffpNoTexel(s, uv) vec4(0.0)

vec4 ffpStage(int cop, int cs1, int cs2, int aop, int as1, int as2, vec4 texel, vec4 current,
              vec4 diffuse, vec4 specular, vec4 manual1, vec4 manual2, vec2 factor)
{
    vec4 c = ffpBlend(cop, ffpSource(cs1, texel, current, diffuse, specular, manual1),
                      ffpSource(cs2, texel, current, diffuse, specular, manual2),
                      factor.x, texel, current, diffuse);
    vec4 a = ffpBlend(aop, ffpSource(as1, texel, current, diffuse, specular, manual1.aaaa),
                      ffpSource(as2, texel, current, diffuse, specular, manual2.aaaa),
                      factor.y, texel, current, diffuse);
    return vec4(c.rgb, a.a);
}

// anim_texture: frame i > 0 of unit k is the sampler ffpTexk_i (bound by
// the front end to a texture unit after the pass's own), frame 0 the unit's
// own; the frame shown is OGRE's texture animator's,
// int(frames x wrap(t / duration)).
#ifdef FFP_FRAME_TIME
uniform float ffpFrameTime;             // time
#define FFP_FRAME_SAMPLER(k, i) uniform sampler2D ffpTex##k##_##i;
#define FFP_FRAME_CASE(k, i) if (frame == i) return texture(ffpTex##k##_##i, uv.xy);
int ffpFrame(float seconds, int frames)
{
    float x = ffpFrameTime / seconds;
    return int((x - floor(x)) * float(frames)) % frames;
}
#endif

#if FFP_UNITS > 0
#ifdef FFP_SAMPLER0
uniform FFP_SAMPLER0 ffpTex0;
#endif
in vec3 ffpUV0;
#ifdef FFP_FRAMES0
FFP_FRAME_SAMPLERS0
vec4 ffpLookupFrames0(sampler2D s, vec3 uv)
{
    int frame = ffpFrame(FFP_FRAMETIME0, FFP_FRAMES0);
    FFP_FRAME_CASES0
    return texture(s, uv.xy);
}
#endif
#endif
#if FFP_UNITS > 1
#ifdef FFP_SAMPLER1
uniform FFP_SAMPLER1 ffpTex1;
#endif
in vec3 ffpUV1;
#ifdef FFP_FRAMES1
FFP_FRAME_SAMPLERS1
vec4 ffpLookupFrames1(sampler2D s, vec3 uv)
{
    int frame = ffpFrame(FFP_FRAMETIME1, FFP_FRAMES1);
    FFP_FRAME_CASES1
    return texture(s, uv.xy);
}
#endif
#endif
#if FFP_UNITS > 2
#ifdef FFP_SAMPLER2
uniform FFP_SAMPLER2 ffpTex2;
#endif
in vec3 ffpUV2;
#ifdef FFP_FRAMES2
FFP_FRAME_SAMPLERS2
vec4 ffpLookupFrames2(sampler2D s, vec3 uv)
{
    int frame = ffpFrame(FFP_FRAMETIME2, FFP_FRAMES2);
    FFP_FRAME_CASES2
    return texture(s, uv.xy);
}
#endif
#endif
#if FFP_UNITS > 3
#ifdef FFP_SAMPLER3
uniform FFP_SAMPLER3 ffpTex3;
#endif
in vec3 ffpUV3;
#ifdef FFP_FRAMES3
FFP_FRAME_SAMPLERS3
vec4 ffpLookupFrames3(sampler2D s, vec3 uv)
{
    int frame = ffpFrame(FFP_FRAMETIME3, FFP_FRAMES3);
    FFP_FRAME_CASES3
    return texture(s, uv.xy);
}
#endif
#endif

#ifdef FFP_FOG_SCENE
uniform vec4 ffpFogColour;              // fog_colour
#ifdef COMPOSITOR_FOG_MODE
#define FFP_FOG_MODE COMPOSITOR_FOG_MODE
#define FFP_FOG_COLOUR ffpFogColour
#endif
#endif
#if defined(FFP_FOG_MODE) && FFP_FOG_MODE > 0
in float ffpFogFactor;                  // 1: no fog (FFP_vp.glsl)
#endif

#if FFP_GBUFFER > 0
layout(location = 0) out vec4 ffpOut0;
#if FFP_GBUFFER > 1
layout(location = 1) out vec4 ffpOut1;
#endif
#else
out vec4 fragColour;
#endif

#ifdef FFP_LIGHTING
// Per-pixel lighting of the scene's light, as OGRE's RTSS SGX_Light_* do:
// the normal is not turned towards the viewer, the diffuse sum is clamped.
vec4 ffpLit(out vec4 specular)
{
    vec3 c = ffpAmbientLight.rgb * FFP_AMBIENT.rgb + FFP_EMISSIVE.rgb;
    vec3 n = normalize(ffpViewNormal);
    vec3 toLight = ffpLightPosition.xyz - ffpViewPos * ffpLightPosition.w;
    float d = length(toLight);
    vec3 l = d > 0.0 ? toLight / d : vec3(0.0, 0.0, 1.0);
    float att = 1.0;
    if (ffpLightPosition.w != 0.0) {
        vec4 k = ffpLightAttenuation;          // range, constant, linear, quadratic
        float denom = k.y + k.z * d + k.w * d * d;
        att = (d > k.x || !(denom > 0.0)) ? 0.0 : 1.0 / denom;
    }
    float nDotL = dot(n, l);
    c = clamp(c + ffpLightDiffuse.rgb * FFP_DIFFUSE.rgb * clamp(nDotL, 0.0, 1.0) * att,
              0.0, 1.0);
    specular = vec4(0.0);
#ifdef FFP_SPECULAR
    if (nDotL > 0.0) {
        vec3 h = normalize(normalize(-ffpViewPos) + l);
        specular.rgb = clamp(ffpLightSpecular.rgb * FFP_SPECULAR_COLOUR.rgb
                             * pow(clamp(dot(n, h), 0.0, 1.0), ffpShininess) * att, 0.0, 1.0);
    }
#endif
    return vec4(c, FFP_DIFFUSE.a);
}
#endif

#if FFP_GBUFFER > 0
// The layouts of OGRE 1.12's GBuffer sub-render state (codes shared with
// compositor/ffp/rtss.py): 1 depth (window-space depth in x), 2 normal
// (view space), 3 viewpos (view space, w = 0), 4 normal_viewdepth (view
// space normal, w = distance to the eye / far clip distance), 5
// diffuse_specular (surface diffuse, w = shininess).
vec4 ffpGBuffer(int layout_, vec4 colour)
{
    vec4 o = colour;
    if (layout_ == 1) o.x = gl_FragCoord.z;
#ifdef FFP_VIEW_SPACE
    if (layout_ == 2) o.xyz = ffpViewNormal;
    if (layout_ == 3) o = vec4(ffpViewPos, 0.0);
#endif
#if FFP_GBUFFER_0 == 4 || FFP_GBUFFER_1 == 4
    if (layout_ == 4) o = vec4(ffpViewNormal, length(ffpViewPos) / ffpFarClip);
#endif
#if FFP_GBUFFER_0 == 5 || FFP_GBUFFER_1 == 5
    if (layout_ == 5) o = vec4(ffpGBufferDiffuse.rgb, ffpGBufferShininess);
#endif
    return o;
}
#endif

void main()
{
    vec4 specular = vec4(0.0);
#ifdef FFP_LIGHTING
    vec4 diffuse = ffpLit(specular);
#elif defined(FFP_VERTEX_COLOUR)
    vec4 diffuse = ffpColour;
#else
    vec4 diffuse = vec4(1.0);
#endif
    vec4 current = diffuse;
#if FFP_UNITS > 0
    FFP_APPLY_UNIT(0, FFP_LOOKUP0)
#endif
#if FFP_UNITS > 1
    FFP_APPLY_UNIT(1, FFP_LOOKUP1)
#endif
#if FFP_UNITS > 2
    FFP_APPLY_UNIT(2, FFP_LOOKUP2)
#endif
#if FFP_UNITS > 3
    FFP_APPLY_UNIT(3, FFP_LOOKUP3)
#endif
    current.rgb += specular.rgb;
#if defined(FFP_FOG_MODE) && FFP_FOG_MODE > 0
    // after texturing and specular, as OGRE's FFP_Lerp of its fog stage
    current = mix(FFP_FOG_COLOUR, current, ffpFogFactor);
#endif
#ifdef FFP_ALPHA_PASSES
    if (!FFP_ALPHA_PASSES(current.a))
        discard;
#endif
#if FFP_GBUFFER > 0
    ffpOut0 = ffpGBuffer(FFP_GBUFFER_0, current);
#if FFP_GBUFFER > 1
    ffpOut1 = ffpGBuffer(FFP_GBUFFER_1, current);
#endif
#else
    fragColour = current;
#endif
}

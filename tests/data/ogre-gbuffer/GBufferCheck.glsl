#version 120
// What OGRE's SSAO/GBuffer (its RTSS "lighting_stage gbuffer normal_viewdepth
// viewpos") wrote, as 8-bit colours, so OGRE's render and ours can be
// compared pixel by pixel. One source, several views (preprocessor_defines):
// SHOW_NORMALS (xyz), SHOW_DEPTH (w = distance / far, and its fine part),
// SHOW_VIEWPOS (xyz), SHOW_CLIPDEPTH (x, the depth layout), SHOW_DIFFUSE_SPECULAR.
varying vec2 oUv0;
uniform sampler2D gbuffer;

void main()
{
    vec4 g = texture2D(gbuffer, oUv0);
#if SHOW_NORMALS
    gl_FragColor = vec4(g.xyz * 0.5 + 0.5, 1.0);
#elif SHOW_DEPTH
    float d = g.w * 8.0;                 // the Cornell box is 15-35 from the camera
    gl_FragColor = vec4(d, fract(d * 16.0), g.w > 0.0 ? 1.0 : 0.0, 1.0);
#elif SHOW_CLIPDEPTH
    // window depth is close to 1 for most of the scene: show its last decimals
    gl_FragColor = vec4(fract(g.x * 64.0), fract(g.x * 1024.0), g.x, 1.0);
#elif SHOW_DIFFUSE_SPECULAR
    gl_FragColor = vec4(g.x, g.z, g.w / 40.0, 1.0);     // diffuse r, b; shininess / 40
#else
    gl_FragColor = vec4(g.xyz / 40.0 + 0.5, 1.0);
#endif
}

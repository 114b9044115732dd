#version 120
// What OGRE's SSAO/GBuffer (its RTSS "lighting_stage gbuffer normal_viewdepth
// viewpos") wrote, as 8-bit colours, so OGRE's render and ours can be
// compared pixel by pixel. One source, three views (preprocessor_defines):
// SHOW_NORMALS (mrt 0 xyz), SHOW_DEPTH (mrt 0 w = distance / far, and its
// fine part), SHOW_VIEWPOS (mrt 1 xyz).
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
#else
    gl_FragColor = vec4(g.xyz / 40.0 + 0.5, 1.0);
#endif
}

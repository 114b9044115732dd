#version 120
// A stand-in for the ShowNormalsFP.glsl of OGRE's SSAO sample (not in
// ../shared), written for this test: the uniform OGRE's SSAO/ShowNormals
// material sets (mrt1, unit 0: SSAO/GBuffer mrt 0), the normal as a colour.
varying vec2 oUv0;
uniform sampler2D mrt1;

void main()
{
    gl_FragColor = vec4(texture2D(mrt1, oUv0).xyz * 0.5 + 0.5, 1.0);
}

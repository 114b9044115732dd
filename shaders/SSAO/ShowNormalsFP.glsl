#version 330 core
// SSAO/ShowNormals_fp: debug view of the G-buffer's view-space normals,
// n * 0.5 + 0.5 as colour (a surface facing the camera is (0.5, 0.5, 1)).
// Background is black. Guards: NaN or Inf normals -> magenta; colour clamped.

uniform sampler2D sNormalDepth;

out vec4 fragColour;

void main()
{
    vec4 nd = texelFetch(sNormalDepth, ivec2(gl_FragCoord.xy), 0);
    if (any(isnan(nd)) || any(isinf(nd))) {
        fragColour = vec4(1.0, 0.0, 1.0, 1.0);
        return;
    }
    fragColour = nd.w > 0.0 ? vec4(clamp(nd.xyz * 0.5 + 0.5, 0.0, 1.0), 1.0)
                            : vec4(0.0, 0.0, 0.0, 1.0);
}

#version 330
// The texture at unit 0, texel for texel (the output is as large as it).
uniform sampler2D src;
out vec4 fragColour;

void main()
{
    fragColour = texelFetch(src, ivec2(gl_FragCoord.xy), 0);
}

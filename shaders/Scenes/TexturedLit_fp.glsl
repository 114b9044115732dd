#version 330 core
// Cathedral/TexturedLit_fp: the texture modulated by the light of
// Cathedral/TexturedLit_vp (per vertex, as BaseWhite's).

uniform sampler2D sDiffuse;

in vec3 oLight;
in vec2 oUv;

out vec4 fragColour;

void main()
{
    fragColour = vec4(texture(sDiffuse, oUv).rgb * oLight, 1.0);
}

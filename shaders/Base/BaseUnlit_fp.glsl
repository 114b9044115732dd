#version 330 core
// Base/Unlit_fp: the surface's diffuse colour, no lighting (BaseWhiteNoLighting).

uniform vec4 surfaceDiffuse;          // surface_diffuse_colour

out vec4 fragColour;

void main()
{
    fragColour = surfaceDiffuse;
}

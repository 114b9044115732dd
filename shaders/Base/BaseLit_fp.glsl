#version 330 core
// Base/Lit_fp: BaseWhite's colour, lit per vertex by Base/Lit_vp.

in vec4 oColour;

out vec4 fragColour;

void main()
{
    fragColour = oColour;
}

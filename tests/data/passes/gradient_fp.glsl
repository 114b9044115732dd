#version 330
// (u, v, 0.25, 1) at each texel centre, v up (GL's convention).
in vec2 oUv0;
out vec4 fragColour;

void main()
{
    fragColour = vec4(oUv0, 0.25, 1.0);
}

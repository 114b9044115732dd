#version 330
// Keeps only the fragments whose centre lies within `radius` of `centre`
// (pixels, GL's window coordinates); writes nothing else of interest.
uniform vec2 centre;
uniform float radius;
out vec4 fragColour;

void main()
{
    if (distance(gl_FragCoord.xy, centre) > radius)
        discard;
    fragColour = vec4(0.0);
}

#version 330 core
// Bench/TexturedLitPerFragment_fp (tools/bench_plain.py --pieces): Cathedral/Stone
// as it was before it lit per vertex: ambient plus one light, Lambert, on a textured
// surface (the lit scene SSAO/Post/Modulate darkens). The light is the
// scene's, as in Base/Lit_fp; normals are turned towards the viewer as
// there (both faces of a mesh whose winding disagrees, silhouettes).

uniform sampler2D sDiffuse;
uniform vec4 ambientLight;            // ambient_light_colour
uniform vec4 lightDiffuse;            // light_diffuse_colour 0
uniform vec4 lightPosition;           // light_position_view_space 0

in vec3 oViewPos;
in vec3 oViewNormal;
in vec2 oUv;

out vec4 fragColour;

void main()
{
    vec3 p = oViewPos;
    vec3 toEye = dot(p, p) > 0.0 ? -normalize(p) : vec3(0.0, 0.0, 1.0);
    vec3 n = oViewNormal;
    // a zero normal would normalise to NaN: fall back to the face normal
    n = dot(n, n) > 1.0e-30 ? normalize(n) : normalize(cross(dFdx(p), dFdy(p)));
    n = dot(n, toEye) < 0.0 ? -n : n;

    vec3 l = lightPosition.xyz - p * lightPosition.w;
    l = dot(l, l) > 0.0 ? normalize(l) : vec3(0.0, 0.0, 1.0);
    float lambert = max(dot(n, l), 0.0);

    vec3 albedo = texture(sDiffuse, oUv).rgb;
    fragColour = vec4(albedo * (ambientLight.rgb + lightDiffuse.rgb * lambert), 1.0);
}

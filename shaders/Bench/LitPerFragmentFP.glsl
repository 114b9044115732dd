#version 330 core
// Bench/LitPerFragment_fp (tools/bench_plain.py --pieces): BaseWhite as it was
// before it lit per vertex: ambient plus one light, Lambert, per fragment.
//
// The "lit scene" that SSAO/Post/Modulate darkens. The light comes from the
// auto constants the executor fills from the scene's light:
// lightPosition = light_position_view_space (for a directional light: the
// direction towards the light, w = 0; for a point light: its position,
// w = 1). Normals are turned towards the viewer: a mesh whose winding
// disagrees with its normals is drawn with both faces (compositor/gl/
// scenedraws.py), and interpolated normals turn away near silhouettes; a
// zero or non-finite normal falls back to the face normal from derivatives.

uniform vec4 ambientLight;            // ambient_light_colour
uniform vec4 lightDiffuse;            // light_diffuse_colour 0
uniform vec4 lightPosition;           // light_position_view_space 0
uniform vec4 surfaceAmbient;          // surface_ambient_colour
uniform vec4 surfaceDiffuse;          // surface_diffuse_colour

in vec3 oViewPos;
in vec3 oViewNormal;

out vec4 fragColour;

void main()
{
    vec3 p = oViewPos;
    float plen = length(p);
    vec3 toEye = plen > 0.0 ? -p / plen : vec3(0.0, 0.0, 1.0);

    vec3 n = oViewNormal;
    float nlen = length(n);
    if (!(nlen > 1.0e-20) || isinf(nlen))
        n = cross(dFdx(p), dFdy(p));
    n = normalize(n);
    if (any(isnan(n)))
        n = toEye;
    if (dot(n, toEye) < 0.0)
        n = -n;

    vec3 l = lightPosition.xyz - p * lightPosition.w;
    float llen = length(l);
    l = llen > 0.0 ? l / llen : vec3(0.0, 0.0, 1.0);
    float lambert = max(dot(n, l), 0.0);

    vec3 c = ambientLight.rgb * surfaceAmbient.rgb
           + lightDiffuse.rgb * surfaceDiffuse.rgb * lambert;
    fragColour = vec4(c, surfaceDiffuse.a);
}

// One light's Lambert term at a vertex, in view space, shared by the lit
// scene's vertex programs (Base/Lit_vp, Cathedral/TexturedLit_vp; why per
// vertex and how the guards were chosen: BaseLit_vp.glsl's header).
// lightPosition = light_position_view_space: w = 0 a direction towards the
// light, w = 1 a point light's position.
float vertexLambert(vec4 vertex, vec3 normal, mat4 worldView, mat4 invTransWorldView,
                    vec4 lightPosition)
{
    vec3 p = (worldView * vertex).xyz;
    float pp = dot(p, p);
    vec3 toEye = pp > 0.0 ? -p * inversesqrt(pp) : vec3(0.0, 0.0, 1.0);

    vec3 n = mat3(invTransWorldView) * normal;
    float nn = dot(n, n);
    n = (nn > 0.0 && !isinf(nn)) ? n * inversesqrt(nn) : toEye;   // NaN fails nn > 0
    n = dot(n, toEye) < 0.0 ? -n : n;

    vec3 l = lightPosition.xyz - p * lightPosition.w;
    float ll = dot(l, l);
    l = ll > 0.0 ? l * inversesqrt(ll) : vec3(0.0, 0.0, 1.0);
    return max(dot(n, l), 0.0);
}

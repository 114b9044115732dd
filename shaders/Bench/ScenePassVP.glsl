#version 330 core
// tools/bench_scene_pass.py: the G-buffer's vertex stage (as
// shaders/SSAO/GBufferVP.glsl), with a variant handing the fragment stage
// the view depth alone instead of the view position (DEPTH_VARYING: four
// interpolated floats instead of six).

in vec3 vertex;
in vec3 normal;

uniform mat4 cWorldViewProj;
uniform mat4 cWorldView;

#ifdef DEPTH_VARYING
out float oViewDepth;
#else
out vec3 oViewPos;
#endif
out vec3 oViewNormal;

void main()
{
    gl_Position = cWorldViewProj * vec4(vertex, 1.0);
    vec3 p = (cWorldView * vec4(vertex, 1.0)).xyz;
#ifdef DEPTH_VARYING
    oViewDepth = -p.z;
#else
    oViewPos = p;
#endif
    oViewNormal = mat3(cWorldView) * normal;
}

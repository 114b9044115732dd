#version 330 core
// Test shader: 3-tap horizontal box blur with clamped edges (texelFetch, so
// filtering plays no part and numpy can compute the same).
uniform sampler2D src;
out vec4 fragColour;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    int w = textureSize(src, 0).x;
    vec4 s = texelFetch(src, ivec2(clamp(p.x - 1, 0, w - 1), p.y), 0)
           + texelFetch(src, p, 0)
           + texelFetch(src, ivec2(clamp(p.x + 1, 0, w - 1), p.y), 0);
    fragColour = s / 3.0;
}

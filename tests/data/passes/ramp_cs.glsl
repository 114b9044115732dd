#version 430
// Stores (x / width, y / height, level, 1) at every texel (x, y) it covers.
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 0, rgba32f) writeonly uniform image2D dst;
uniform float level;

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(dst);
    if (p.x >= size.x || p.y >= size.y)
        return;
    imageStore(dst, p, vec4(float(p.x) / float(size.x), float(p.y) / float(size.y), level, 1.0));
}

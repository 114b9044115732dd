#version 430
// dst = 2 * src, texel by texel: src sampled (unit 0), dst an image (unit 1).
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
uniform sampler2D src;
layout(binding = 1, rgba32f) writeonly uniform image2D dst;

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(dst))))
        return;
    imageStore(dst, p, 2.0 * texelFetch(src, p, 0));
}

#version 430
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 0, rgba32f) writeonly uniform image2D dst;

void main()
{
    imageStore(dst, ivec2(gl_GlobalInvocationID.xy), undeclared_colour);
}

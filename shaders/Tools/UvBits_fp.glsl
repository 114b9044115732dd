#version 330 core
// tools/ogre_uv_probe.py: the bits of the interpolated uv0 (u when axis > 0.5,
// else v) as colour, low three bytes (part 0) or the high one (part 1), so
// that an 8-bit window shows exactly what the rasteriser interpolated.
in vec2 oUv0;
out vec4 fragColour;
uniform float part;
uniform float axis;

void main()
{
    uint b = floatBitsToUint(axis > 0.5 ? oUv0.x : oUv0.y);
    if (part > 0.5)
        b = b >> 24u;
    fragColour = vec4(float(b & 255u), float((b >> 8u) & 255u), float((b >> 16u) & 255u),
                      255.0) / 255.0;
}

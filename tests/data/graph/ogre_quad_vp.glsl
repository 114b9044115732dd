#version 330 core
// Test shader written the way OGRE's quad programs are: the texture
// coordinate comes from the sign of the quad's corner, v = 0 at the top.
uniform mat4 worldViewProj;
in vec4 vertex;
out vec2 oUv0;
void main()
{
    gl_Position = worldViewProj * vertex;
    vec2 corner = sign(vertex.xy);
    oUv0 = vec2(corner.x + 1.0, 1.0 - corner.y) * 0.5;
}

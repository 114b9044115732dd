#version 120
// Test shader in OGRE's old GLSL style: attribute/varying, worldViewProj.
uniform mat4 worldViewProj;
attribute vec4 vertex;
attribute vec2 uv0;
varying vec2 uv;
void main() { gl_Position = worldViewProj * vertex; uv = uv0; }

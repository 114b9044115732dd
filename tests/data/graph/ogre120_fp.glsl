#version 120
// Test shader in OGRE's old GLSL style: gl_FragColor, texture2D.
uniform sampler2D src;
uniform float gain;
varying vec2 uv;
void main() { gl_FragColor = texture2D(src, uv) * gain; }

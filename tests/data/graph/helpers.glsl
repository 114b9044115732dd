// Included by include_fp.glsl and broken_include_fp.glsl.
float half_of(float x) { return x * 0.5; }

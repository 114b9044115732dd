#version 330 core
// SSAO/Post/Modulate_fp: the lit scene times the filtered accessibility.
//
// What it computes: colour = scene.rgb * A, alpha = scene.a, where scene is
// the simply lit scene (ambient + one light) captured by SSAO/GBuffer with
// `input previous`, and A the filtered occlusion captured by
// SSAO/Post/Modulate's own `input previous` target. As in the seed, the
// accessibility darkens the whole lit colour (not only its ambient term).
// Guards: NaN accessibility -> 1, else clamped to [0, 1].

uniform sampler2D sSSAO;             // filtered accessibility (r)
uniform sampler2D sScene;            // lit scene

out vec4 fragColour;

float saneAO(float a) { return isnan(a) ? 1.0 : clamp(a, 0.0, 1.0); }

void main()
{
    ivec2 pix = ivec2(gl_FragCoord.xy);
    float a = saneAO(texelFetch(sSSAO, pix, 0).r);
    vec4 scene = texelFetch(sScene, pix, 0);
    fragColour = vec4(scene.rgb * a, scene.a);
}

#version 330 core
// SSAO/BackFaceDepth_fp: the view depth of the back faces the scene's
// render_scene of scheme BackFaceDepth draws (SSAO/BackFaceDepth culls
// front faces; the depth test keeps the nearest), for the thickness of
// SSAO/VisibilityBitmaskBackFaces: behind a closed object's visible front
// face, the nearest back face is the far side of that object.
//
// Guards: the target is cleared to 0 (no back face); every written depth is
// > 0 (a fragment at the eye would otherwise read as none).

in vec3 oViewPos;
in vec3 oViewNormal;

out float oBackDepth;

void main()
{
    oBackDepth = max(-oViewPos.z, 1.0e-30);
}

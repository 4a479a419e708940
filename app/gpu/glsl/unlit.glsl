#version 330 core
// unlit.glsl: glDisable(GL_LIGHTING): every fragment takes the object's colour (glColor,
// clamped to [0, 1]); fog still applies.

#include "lighting.glsl"

#if defined FOG
smooth VARYING vec3 v_position_eye;   // SMOOTH_OUT / SMOOTH_IN: lighting.glsl
#endif

#if defined VERTEX_SHADER

// u_object (lighting.glsl): the object's transforms.

in vec3 in_position;

void main() {
    gl_Position = u_object.clip_from_object * vec4(in_position, 1.0);
#if defined FOG
    v_position_eye = SMOOTH_OUT((u_object.view_from_object * vec4(in_position, 1.0)).xyz);
#endif
}

#elif defined FRAGMENT_SHADER

out vec4 f_color;

void main() {
    vec4 c = clamp(u_material.color, 0.0, 1.0);
#if defined FOG
    c = apply_fog(c, fog_distance(SMOOTH_IN(v_position_eye)));
#endif
    f_color = c;
}

#endif

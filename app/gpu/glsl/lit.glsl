#version 330 core
// lit.glsl: a lit object, shaded flat, Gouraud or Phong (glShadeModel plus the lecture's
// per-pixel Phong shading). Flat and Gouraud light the vertices, as fixed-function GL does;
// Phong interpolates the normal, renormalizes it per pixel and lights there.

#include "lighting.glsl"

// Written with SMOOTH_OUT / COLOR_OUT and read with SMOOTH_IN / COLOR_IN (lighting.glsl):
// perspective-correct or screen-space interpolation, by define.
smooth VARYING vec3 v_position_eye;   // for Phong shading and for the fog distance
#if defined SHADING_PHONG
smooth VARYING vec3 v_normal_eye;
#else
// The colours lit at the vertices, already clamped (GL clamps before interpolating). Two-
// sided lighting lights every vertex twice, as GL does, and the fragment picks the side.
COLOR_QUALIFIER VARYING vec4 v_front_primary;
#if defined SEPARATE_SPECULAR
COLOR_QUALIFIER VARYING vec3 v_front_secondary;
#endif
#if defined TWO_SIDE
COLOR_QUALIFIER VARYING vec4 v_back_primary;
#if defined SEPARATE_SPECULAR
COLOR_QUALIFIER VARYING vec3 v_back_secondary;
#endif
#endif
#endif

#if defined VERTEX_SHADER

// u_object (lighting.glsl): the object's transforms.

in vec3 in_position;
in vec3 in_normal;
#if defined SHADING_FLAT && defined LECTURE_E8
// The lecture's flat shading (E8): light the face normal at the triangle's centroid.
in vec3 in_centroid;
in vec3 in_face_normal;
#endif

void main() {
    vec4 p_eye = u_object.view_from_object * vec4(in_position, 1.0);
    gl_Position = u_object.clip_from_object * vec4(in_position, 1.0);
    v_position_eye = SMOOTH_OUT(p_eye.xyz);
#if defined SHADING_PHONG
    v_normal_eye = SMOOTH_OUT(u_object.normal_from_object * in_normal);
#else
#if defined SHADING_FLAT && defined LECTURE_E8
    vec3 p = (u_object.view_from_object * vec4(in_centroid, 1.0)).xyz;
    vec3 n = u_object.face_normal_sign
           * normalize_floor(u_object.normal_from_object * in_face_normal, DIRECTION_FLOOR);
#else
    vec3 p = p_eye.xyz;
    vec3 n = normalize_floor(u_object.normal_from_object * in_normal, DIRECTION_FLOOR);
#endif
    vec4 primary;
    vec3 secondary;
    lit_color(p, n, FRONT, primary, secondary);
    v_front_primary = COLOR_OUT(primary);
#if defined SEPARATE_SPECULAR
    v_front_secondary = COLOR_OUT(secondary);
#endif
#if defined TWO_SIDE
    lit_color(p, -n, BACK, primary, secondary);
    v_back_primary = COLOR_OUT(primary);
#if defined SEPARATE_SPECULAR
    v_back_secondary = COLOR_OUT(secondary);
#endif
#endif
#endif
}

#elif defined FRAGMENT_SHADER

out vec4 f_color;

void main() {
    vec3 p = SMOOTH_IN(v_position_eye);
    vec4 primary;
    vec3 secondary = vec3(0.0);
#if defined SHADING_PHONG
    vec3 n = normalize_floor(SMOOTH_IN(v_normal_eye), NORMAL_FLOOR);
#if defined TWO_SIDE
    // One lighting per fragment: the side picks the material and the normal's sign (an
    // if/else around two lit_color calls ran both on llvmpipe: two-sided Phong 1.35x).
    lit_color(p, gl_FrontFacing ? n : -n, gl_FrontFacing ? FRONT : BACK, primary, secondary);
#else
    lit_color(p, n, FRONT, primary, secondary);
#endif
#else
    primary = COLOR_IN(v_front_primary);
#if defined SEPARATE_SPECULAR
    secondary = COLOR_IN(v_front_secondary);
#endif
#if defined TWO_SIDE
    if (!gl_FrontFacing) {
        primary = COLOR_IN(v_back_primary);
#if defined SEPARATE_SPECULAR
        secondary = COLOR_IN(v_back_secondary);
#endif
    }
#endif
#endif
    vec4 c = color_sum(primary, secondary);
#if defined FOG
    c = apply_fog(c, fog_distance(p));
#endif
    f_color = c;
}

#endif

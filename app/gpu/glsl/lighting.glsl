// lighting.glsl: the lighting equation, term by term (OpenGL 2.1, 2.14.1). By default
// OpenGL's equation in the lecture's names, as core/lighting.py computes it:
//
//     i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot,j d_j (i_amb,j + i_diff,j + i_spec,j)
//
// (the lecture's c_spot (i_amb + d (i_diff + i_spec)), ambient not attenuated, is erratum
// E5, compiled in under LECTURE_E5).
// Function for function the mirror of app/core/lighting.py and app/core/fog.py, except the
// terms that do not depend on the point, which core/lighting.py itself computes once per
// object (FaceProducts below); see SEMANTICS.md for the exact rules. Everything is in eye
// space; the renderer transforms the lights there once per frame. Included by lit.glsl and
// unlit.glsl (programs.py pastes it in); which parts exist is decided by the #define block
// programs.py writes from Features.
// The guard constants (HALFWAY_EPS, ATTENUATION_FLOOR, NORMAL_FLOOR, DIRECTION_FLOOR,
// FOG_EXPONENT_CAP) are core/lighting.py's and core/fog.py's, defined by programs.py too.

// ---- Interpolation qualifiers --------------------------------------------------------------

#if defined VERTEX_SHADER
#define VARYING out
#else
#define VARYING in
#endif

// Perspective-correct (GL's default) or screen-space interpolation (the lecture's scanline
// formulas, GLSL's `noperspective`). Mesa 22's llvmpipe returns NaN for `noperspective`
// outputs of triangles it has to clip (past its guard band), so screen-space values are made
// from perspective-correct ones: interpolating a w_clip perspective-correctly gives
// (sum_i lambda_i a_i) / (sum_i lambda_i / w_i), and gl_FragCoord.w = sum_i lambda_i / w_i, so
// the product is sum_i lambda_i a_i, linear in screen space over the whole triangle, clipped
// or not (what GL specifies for noperspective).
#if defined INTERPOLATION_SCREEN
#define SMOOTH_OUT(a) ((a) * gl_Position.w)
#define SMOOTH_IN(a) ((a) * gl_FragCoord.w)
#else
#define SMOOTH_OUT(a) (a)
#define SMOOTH_IN(a) (a)
#endif

// GL_FLAT: the whole triangle takes its provoking (last) vertex's colour.
#if defined SHADING_FLAT
#define COLOR_QUALIFIER flat
#define COLOR_OUT(a) (a)
#define COLOR_IN(a) (a)
#else
#define COLOR_QUALIFIER smooth
#define COLOR_OUT(a) SMOOTH_OUT(a)
#define COLOR_IN(a) SMOOTH_IN(a)
#endif

#define N_LIGHTS (N_DIRECTIONAL + N_POINT + N_SPOT)

// ---- Uniform blocks (layouts: app/gpu/layout.py, one numpy dtype each) --------------------

#if defined LIGHTING
// The products of a material's and a light's colours do not vary over an object, so the
// renderer makes them once per object and light on the CPU, with core/lighting.py's own
// functions (after glColorMaterial): GL keeps the same state (GLSL 1.20's
// gl_FrontLightProduct and gl_FrontLightModelProduct.sceneColor). Per fragment only the
// factors that depend on the point are left: n . l, the specular power, d and c_spot.
// (Multiplying them per fragment made the Phong program 1.16x a hand-written one.)
#if N_LIGHTS > 0
struct LightProducts {
    vec4 ambient;      // i_amb = m_amb (x) s_amb
    vec4 diffuse;      // m_diff (x) s_diff
    vec4 specular;     // m_spec (x) s_spec
};
#endif

struct FaceProducts {
    vec4 scene;        // rgb: m_emi + a_glob (x) m_amb; a: m_diff's alpha, clamped to [0, 1]
    float m;           // the shininess m (s_rm)
#if N_LIGHTS > 0
    LightProducts light[N_LIGHTS];   // directional lights, then point, then spot
#endif
};
#endif

layout(std140) uniform MaterialBlock {
#if defined LIGHTING
    FaceProducts face[2];  // [FRONT] and [BACK], two-sided lighting's back material
#endif
    vec4 color;            // glColor: the unlit colour
} u_material;

#if defined LIGHTING
// Which face a fragment is lit as: an index into u_material.face, read in place (a
// FaceProducts passed by value is a copy of every light's products, per fragment).
#define FRONT 0
#define BACK 1

#if N_DIRECTIONAL > 0
// Where the lights are; their colours s_amb, s_diff, s_spec are in the FaceProducts.
struct DirectionalLight {
    vec3 direction;    // l: unit vector towards the light
};
#endif

#if N_POINT > 0
struct PointLight {
    vec3 position;     // s_pos
    vec3 attenuation;  // (s_c, s_l, s_q)
};
#endif

#if N_SPOT > 0
struct SpotLight {
    vec3 position;
    float spot_exponent;     // s_exp
    vec3 attenuation;
    float spot_cos_cutoff;   // cos(cutoff); -1 for cutoff = 180
    vec3 spot_direction;     // s_dir, unit
};
#endif

#if N_LIGHTS > 0
layout(std140) uniform LightsBlock {
#if N_DIRECTIONAL > 0
    DirectionalLight directional[N_DIRECTIONAL];
#endif
#if N_POINT > 0
    PointLight point[N_POINT];
#endif
#if N_SPOT > 0
    SpotLight spot[N_SPOT];
#endif
} u_lights;
#endif

#endif // LIGHTING

#if defined VERTEX_SHADER
// One object's transforms, in a buffer of the object's own (app/gpu/layout.py OBJECT_BLOCK).
layout(std140) uniform ObjectBlock {
    mat4 clip_from_object;
    mat4 view_from_object;
    mat3 normal_from_object;   // inverse transpose of view_from_object's 3x3
    float face_normal_sign;    // -1 when view_from_object mirrors (det < 0): lecture E8
} u_object;
#endif

#if defined FOG
layout(std140) uniform FogBlock {
    vec4 color;        // c_fog
    float density;     // lambda
    float start;       // z0
    float end;         // z1
} u_fog;
#endif

// ---- Small helpers ---------------------------------------------------------------------------

// v / |v|, with the length floored so a zero vector stays zero (normalize(vec3(0)) is NaN).
vec3 normalize_floor(vec3 v, float floor_length) {
    return v / max(length(v), floor_length);
}

#if defined LIGHTING

// x (.) y = max(x . y, 0)
float dot_pos(vec3 x, vec3 y) {
    return max(dot(x, y), 0.0);
}

// x^m for GL: the base clamped to >= 0 first (pow of a negative number is NaN on the GPU)
// and 0^0 = 1, as GL's rule says (llvmpipe's pow(0, 0) gives 0).
float spec_pow(float x, float m) {
    return m == 0.0 ? 1.0 : pow(max(x, 0.0), m);
}

#if defined LECTURE_E1 || defined LECTURE_E2
// x^m as the lecture writes it, with x possibly negative: for a whole m the real power
// ((-x)^2 = x^2, (-x)^3 = -x^3, as numpy computes it); for a fractional m it is undefined
// (NaN on llvmpipe, whose max() then drops it: here CPU and GPU disagree, SEMANTICS.md E2).
float lecture_pow(float x, float m) {
    if (m == 0.0) return 1.0;
    if (x >= 0.0) return pow(x, m);
    if (m == floor(m)) return (mod(m, 2.0) == 0.0 ? 1.0 : -1.0) * pow(-x, m);
    return pow(x, m);
}
#endif

// ---- The terms, with the lecture's names -------------------------------------------------------

// m_emi + a_glob (x) m_amb and i_amb = m_amb (x) s_amb do not depend on the point: the
// FaceProducts hold them (core/lighting.py's m_emi, a_glob and i_amb made them).

// i_diff = (n . l) m_diff (x) s_diff with n . l taken as max(n . l, 0) (GL); md_sd is the
// product m_diff (x) s_diff. LECTURE_E7: n . l as written, negative on the dark side.
vec3 i_diff(vec3 n, vec3 l, vec3 md_sd) {
#if defined LECTURE_E7
    float n_l = dot(n, l);
#else
    float n_l = dot_pos(n, l);
#endif
    return n_l * md_sd;
}

// GL's f_i: 1 where n . l > 0, else 0 (no highlight on the dark side).
float f_lit(vec3 n, vec3 l) {
    return dot(n, l) > 0.0 ? 1.0 : 0.0;
}

#if defined SPECULAR_BLINN
// i_spec = f (n (.) h)^m m_spec (x) s_spec, h = (l + v) / |l + v|; 0 where l = -v.
// ms_ss is the product m_spec (x) s_spec.
// LECTURE_E1: max(0, (h . v)^m), which does not depend on n.
vec3 i_spec_blinn(vec3 n, vec3 l, vec3 v, float m, vec3 ms_ss) {
    vec3 s = l + v;
    float s2 = dot(s, s);
    if (s2 < HALFWAY_EPS) return vec3(0.0);
    vec3 h = s * inversesqrt(s2);
#if defined LECTURE_E1
    float k = max(0.0, lecture_pow(max(dot(h, v), 0.0), m));
#else
    float k = f_lit(n, l) * spec_pow(dot_pos(n, h), m);
#endif
    return k * ms_ss;
}
#endif

#if defined SPECULAR_PHONG
// i_spec = f max(r . v, 0)^m m_spec (x) s_spec, r = 2 (n . l) n - l.
// LECTURE_E2: max(0, (r . v)^m) as written: no f, the power of a possibly negative number.
vec3 i_spec_phong(vec3 n, vec3 l, vec3 v, float m, vec3 ms_ss) {
    vec3 r = 2.0 * dot(n, l) * n - l;
#if defined LECTURE_E2
    float k = max(0.0, lecture_pow(dot(r, v), m));
#else
    float k = f_lit(n, l) * spec_pow(max(dot(r, v), 0.0), m);
#endif
    return k * ms_ss;
}
#endif

#if defined ATTENUATION && (N_POINT + N_SPOT) > 0
#if !defined ATTENUATION_CONSTANT && !defined ATTENUATION_LINEAR && !defined ATTENUATION_QUADRATIC
// A Features made by hand, with attenuation but no terms named: all three.
#define ATTENUATION_CONSTANT 1
#define ATTENUATION_LINEAR 1
#define ATTENUATION_QUADRATIC 1
#endif
// d = 1 / (s_c + s_l |s_pos - p| + s_q |s_pos - p|^2), the denominator floored at
// ATTENUATION_FLOOR so all-zero coefficients, or distance 0 with s_c = 0, stay finite.
// Only the coefficients some light has off GL's default (1, 0, 0) are read (Features'
// attenuation_terms): on llvmpipe each uniform a fragment reads is a gather, and the default
// ones give the same sum (1 + s_l r + 0 r^2 = 1 + s_l r).
float d(vec3 s_att, float dist) {
#if defined ATTENUATION_CONSTANT
    float k = s_att.x;
#else
    float k = 1.0;
#endif
#if defined ATTENUATION_LINEAR
    k += s_att.y * dist;
#endif
#if defined ATTENUATION_QUADRATIC
    k += s_att.z * dist * dist;
#endif
    return 1.0 / max(k, ATTENUATION_FLOOR);
}
#endif

#if N_SPOT > 0
// c_spot = max(-l . s_dir, 0)^s_exp inside the cone (-l . s_dir >= cos(cutoff)), 0 outside,
// 1 for cutoff = 180 (GL). LECTURE_E6: no cone at all.
float c_spot(vec3 l, vec3 s_dir, float s_exp, float cos_cutoff) {
    float cos_dir = dot(-l, s_dir);
#if defined LECTURE_E6
    return spec_pow(cos_dir, s_exp);
#else
    if (cos_cutoff <= -1.0) return 1.0;
    return cos_dir >= cos_cutoff ? spec_pow(cos_dir, s_exp) : 0.0;
#endif
}
#endif

// ---- The whole equation ------------------------------------------------------------------------

// v: towards the eye, or (0, 0, 1) for GL's infinite viewer.
vec3 view_vector(vec3 p) {
#if defined LOCAL_VIEWER
    return normalize_floor(-p, DIRECTION_FLOOR);
#else
    return vec3(0.0, 0.0, 1.0);
#endif
}

#if defined SPECULAR_PHONG
#define I_SPEC i_spec_phong
#else
#define I_SPEC i_spec_blinn
#endif

// Light the eye-space point p with unit normal n on the given face (FRONT or BACK).
// `primary` gets emission, ambients and diffuse, `secondary` the specular; the caller
// clamps (lit_color).
void light(vec3 p, vec3 n, int face, out vec3 primary, out vec3 secondary) {
    vec3 v = view_vector(p);
    float m = u_material.face[face].m;
    primary = u_material.face[face].scene.rgb;   // m_emi + a_glob (x) m_amb
    secondary = vec3(0.0);
#if N_DIRECTIONAL > 0
    for (int i = 0; i < N_DIRECTIONAL; ++i) {
        LightProducts P = u_material.face[face].light[i];
        vec3 l = u_lights.directional[i].direction;
        primary += P.ambient.rgb + i_diff(n, l, P.diffuse.rgb);
        secondary += I_SPEC(n, l, v, m, P.specular.rgb);
    }
#endif
#if N_POINT > 0
    for (int i = 0; i < N_POINT; ++i) {
        PointLight li = u_lights.point[i];
        LightProducts P = u_material.face[face].light[N_DIRECTIONAL + i];
        vec3 to_light = li.position - p;
        float dist = length(to_light);
        vec3 l = to_light / max(dist, DIRECTION_FLOOR);
        vec3 amb = P.ambient.rgb;   // i_amb
        vec3 diff = i_diff(n, l, P.diffuse.rgb);
        vec3 spec = I_SPEC(n, l, v, m, P.specular.rgb);
#if defined ATTENUATION
        float att = d(li.attenuation, dist);
#if defined LECTURE_E5
        primary += amb + att * diff;        // i_amb + d (i_diff + i_spec)
#else
        primary += att * (amb + diff);      // GL: d (i_amb + i_diff + i_spec)
#endif
        secondary += att * spec;
#else
        primary += amb + diff;
        secondary += spec;
#endif
    }
#endif
#if N_SPOT > 0
    for (int i = 0; i < N_SPOT; ++i) {
        SpotLight li = u_lights.spot[i];
        LightProducts P = u_material.face[face].light[N_DIRECTIONAL + N_POINT + i];
        vec3 to_light = li.position - p;
        float dist = length(to_light);
        vec3 l = to_light / max(dist, DIRECTION_FLOOR);
        float spot = c_spot(l, li.spot_direction, li.spot_exponent, li.spot_cos_cutoff);
        vec3 amb = P.ambient.rgb;   // i_amb
        vec3 diff = i_diff(n, l, P.diffuse.rgb);
        vec3 spec = I_SPEC(n, l, v, m, P.specular.rgb);
#if defined ATTENUATION
        float att = d(li.attenuation, dist);
#if defined LECTURE_E5
        primary += spot * (amb + att * diff);   // c_spot (i_amb + d (i_diff + i_spec))
#else
        primary += spot * att * (amb + diff);
#endif
        secondary += spot * att * spec;
#else
        primary += spot * (amb + diff);
        secondary += spot * spec;
#endif
    }
#endif
    // i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot,j d_j (i_amb,j + i_diff,j + i_spec,j)
    //       = primary + secondary
}

// The colour GL hands to rasterization: clamped to [0, 1]. With GL_SEPARATE_SPECULAR_COLOR
// the primary and the secondary colour are clamped apart (and summed after texturing: in
// color_sum). Alpha is the diffuse material's.
void lit_color(vec3 p, vec3 n, int face, out vec4 primary, out vec3 secondary) {
    vec3 c_primary, c_secondary;
    light(p, n, face, c_primary, c_secondary);
    float alpha = u_material.face[face].scene.a;
#if defined SEPARATE_SPECULAR
    primary = vec4(clamp(c_primary, 0.0, 1.0), alpha);
    secondary = clamp(c_secondary, 0.0, 1.0);
#else
    primary = vec4(clamp(c_primary + c_secondary, 0.0, 1.0), alpha);
    secondary = vec3(0.0);
#endif
}

#endif // LIGHTING

// primary + secondary, clamped again (GL 2.1, 3.9 colour sum).
vec4 color_sum(vec4 primary, vec3 secondary) {
    return vec4(clamp(primary.rgb + secondary, 0.0, 1.0), primary.a);
}

// ---- Fog (OpenGL 2.1, 3.10) -----------------------------------------------------------------------

#if defined FOG
// The eye distance z: |z_eye| (Mesa) or the radial distance |p|.
float fog_distance(vec3 p) {
#if defined FOG_RADIAL
    return length(p);
#else
    return abs(p.z);
#endif
}

// GL's f, clamped to [0, 1]: 1 means no fog, 0 only fog.
//   LINEAR f = (end - z) / (end - start)   EXP f = e^{-density z}   EXP2 f = e^{-(density z)^2}
float fog_factor(float z) {
#if defined FOG_LINEAR
    // start == end: GL leaves it undefined. Ours (as the cpu): 1 before end, 0 from it.
    // (Mesa's fixed function differs: clamp(z - end); docs/DESIGN.md.)
    if (u_fog.end == u_fog.start) return z < u_fog.end ? 1.0 : 0.0;
    float f = (u_fog.end - z) / (u_fog.end - u_fog.start);
#else
    // density 0 is no fog even at z = inf (0 * inf would be NaN); the cap keeps exp finite.
    float density_z = u_fog.density == 0.0 ? 0.0 : min(u_fog.density * z, FOG_EXPONENT_CAP);
#if defined FOG_EXP
    float f = exp(-density_z);
#else
    float f = exp(-density_z * density_z);
#endif
#endif
    return clamp(f, 0.0, 1.0);
}

// C' = f C + (1 - f) C_fog, alpha unchanged.
// LECTURE_E3: c' = (1 - phi) c + phi c_fog with phi = e^{-lambda z} for EXP and EXP2 (the
// fragment is the one fogged away nearby), and phi = (z - z0) / (z1 - z0) = 1 - f for LINEAR.
vec4 apply_fog(vec4 c, float z) {
    float f = fog_factor(z);
#if defined LECTURE_E3
#if defined FOG_LINEAR
    float phi = 1.0 - f;
#else
    float phi = f;
#endif
    return vec4((1.0 - phi) * c.rgb + phi * u_fog.color.rgb, c.a);
#else
    return vec4(f * c.rgb + (1.0 - f) * u_fog.color.rgb, c.a);
#endif
}
#endif // FOG

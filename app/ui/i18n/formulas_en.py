"""The formula overlay in English: the same keys as formulas_eu.py."""

STRINGS: dict[str, str] = {
    # Titles
    "h_lighting": "Lighting model",
    "h_ambient": "Ambient light",
    "h_emission": "Emission",
    "h_diffuse": "Diffuse reflection",
    "h_specular_blinn": "Specular reflection (Blinn)",
    "h_specular_phong": "Specular reflection (Phong)",
    "h_attenuation": "Attenuation",
    "h_spot": "Spotlight",
    "h_shading": "Shading",
    "h_scanline": "Scanline",
    "h_fog": "Fog",
    "h_blend": "Blending",
    # Labels
    "values_label": "**With this scene's values:**",
    "pixel_label": "**At the selected pixel:**",
    "light_label": "{gl} ({kind}):",
    "kind_directional": "directional light",
    "kind_point": "point light",
    "kind_spot": "spotlight",
    "otherwise": "otherwise",
    "result": "result",
    # Errata: the label, what runs
    "note_label": "**Note ({e}).**",
    "status_lecture": "This scene computes the lecture's form.",
    "status_gl": "This scene computes OpenGL's form.",
    # The whole equation
    "no_lights": "No light is on: only the global ambient light and emission.",
    "sum_lights": "The sum runs over the {n} lights that are on.",
    "mixed_spot": "For the lights that are not spotlights, {c}.",
    "mixed_d": "For directional lights and lights without attenuation, {d}.",
    "separate_specular": "{gl}: the specular term is clamped to [0, 1] on its own, then added "
    "to the rest.",
    "two_side": "Two-sided lighting: back faces use the back material and {n}.",
    "color_material": "{gl}: the object's colour (`glColor`) replaces one material parameter.",
    "lighting_off": "Lighting is off (`glDisable(GL_LIGHTING)`): the pixel's colour is the "
    "object's colour (`glColor`).",
    # At a pixel
    "pixel_nv": "The normal {n} and the view vector {v}.",
    "pixel_sum": "The sum, before clamping to [0, 1] (the pixel's colour):",
    "pixel_clamped": "The pixel's colour after clamping (before fog and blending): {c}.",
    # Ambient, emission
    "ambient_text": "{a}: the global ambient light; {m}: the material's ambient coefficient; "
    "{s}: the light's ambient intensity. The {x} operator multiplies component by component.",
    "emission_text": "{m}: the light the object itself emits ({gl}); it needs no light source.",
    "inactive_emission": "The material emits no light: {m}.",
    # Diffuse
    "diffuse_text": "{n}: the unit surface normal; {l}: the unit vector from the point to the "
    "light (for a directional light, the (x, y, z) of its GL_POSITION, which points towards "
    "the light).",
    "E7_note": "The lecture writes {lecture}; OpenGL uses {gl}. As written, the factor is "
    "negative on the dark side and takes light away.",
    # Specular
    "f_def": "{f1} when {cond}, else {f0}: no highlight on the dark side.",
    "v_infinite": "{v}: the viewer is at infinity ({gl} off).",
    "v_local": "{v}: the unit vector from the point to the viewer (local viewer, {gl} on).",
    "shininess": "Shininess: {m} ({gl}).",
    "E1_note": "The lecture writes {lecture}; OpenGL computes {gl}. The lecture's form does not "
    "depend on the normal {n}: with a directional light and an infinite viewer the same "
    "highlight shows everywhere.",
    "E2_note": "The lecture writes {lecture}; OpenGL computes {gl}. As written, an even {m} "
    "gives a highlight on the dark, unlit side too (a bright rim), and a fractional {m} "
    "gives NaN (a power of a negative number); CPU and GPU disagree.",
    # Attenuation
    "attenuation_text": "{dist}: the distance between the light's position {pos} and the point "
    "{p}; {sc}, {sl} and {sq}: constant, linear and quadratic attenuation.",
    "E4_note": "The lecture sets the rule {rule}; OpenGL has no such rule (the default is "
    "(1, 0, 0)). A small sum amplifies the light near the source: with {sc}, ten times. At the "
    "source itself (distance 0) d = 1/s_c; with s_c = 0 it is undefined (∞), and the "
    "computation floors the denominator at 10⁻⁶ so as not to divide by zero: hence a large "
    "finite number such as d = 1000000.",
    "E4_status": "The rule takes no part in the computation: this scene uses the coefficients "
    "as they are.",
    "E4_ok": "{sum}: the lecture's rule holds; at the source itself {d}.",
    "E4_bad": "{sum}: the lecture's rule does not hold; at the source itself {d}.",
    "E4_undefined": "{d} (not defined: with {sc} the denominator is 0 there; the computation "
    "floors it at {floor} so as not to divide by zero, which is why it gives the large finite "
    "number {guarded})",
    "E5_note": "The lecture writes {lecture}: the ambient light {amb} is not attenuated; "
    "OpenGL computes {gl}. With attenuation on, each light's ambient term differs between the "
    "two forms.",
    "inactive_attenuation": "No attenuation: directional lights or coefficients (1, 0, 0), so "
    "{d}.",
    # Spotlight
    "spot_text": "{l}: the light vector; {dir}: the cone's axis; {exp}: the spot exponent; "
    "{cut}: the cone's half angle ({gl}).",
    "E6_note": "The lecture writes {lecture}, with no cone; OpenGL also has a cutoff angle: "
    "outside the cone {c}. Without the cone the light has no sharp edge.",
    "inactive_spot": "There is no spotlight in the scene.",
    # Shading
    "shading_flat": "Flat shading (`glShadeModel(GL_FLAT)`): every pixel of a triangle has the "
    "same colour.",
    "shading_gouraud": "Gouraud (`glShadeModel(GL_SMOOTH)`, the default): the intensity is "
    "computed at the vertices and interpolated across the pixels inside.",
    "shading_phong": "Phong: the vertices' normals are interpolated across the pixels inside, "
    "and the intensity is computed at each pixel. OpenGL 2.1's fixed function does not do "
    "this (it lights the vertices only); our GLSL programs and the CPU do.",
    "E8_note": "The lecture says \"OpenGL takes one vertex's value\"; OpenGL, precisely, takes "
    "the colour of the triangle's **last** vertex (the provoking vertex). When the vertices "
    "have different colours, which vertex it is matters.",
    "E8_lecture": "This scene computes the lecture's form: the polygon's normal, lit at the "
    "triangle's centroid.",
    "E8_gl": "This scene computes OpenGL's form: the last vertex's colour.",
    "phong_normalize": "The interpolated normal {np} is not unit length: it is normalized at "
    "each pixel, {n}, before lighting.",
    "interp_perspective": "Interpolation is perspective-correct (the GPU's default); the "
    "lecture's formulas are linear in screen space, and the difference shows on triangles "
    "seen in strong perspective.",
    "interp_screen": "Interpolation is linear in screen space, as in the lecture's formulas "
    "(GLSL {gl}).",
    "scanline_text_I": "{q1}, {q2} and {q3}: the intensities at the vertices; {qa} and {qb}: "
    "those where scanline {y} crosses the triangle's edges; {qp}: that of pixel {x} between "
    "{xa} and {xb}.",
    "scanline_text_N": "{q1}, {q2} and {q3}: the normals at the vertices; {qa} and {qb}: "
    "those where scanline {y} crosses the triangle's edges; {qp}: that of pixel {x} between "
    "{xa} and {xb}.",
    "scanline_incremental": "To be faster, from one pixel of a line to the next:",
    "scanline_flat": "Flat shading has nothing to interpolate: the whole triangle has one "
    "colour.",
    # Fog
    "fog_text": "{cp}: the pixel's colour; {cfog}: the fog colour (usually grey); {phi}: the fog "
    "coefficient, clamped to [0, 1].",
    "fog_z_eye_z": "{z}: the depth from the viewpoint, |z| in eye space (as Mesa does).",
    "fog_z_radial": "{z}: the radial distance to the viewpoint, {p}.",
    "fog_gl": "OpenGL writes {gl}, where {rel}.",
    "fog_linear_ok": "In linear mode the lecture's {phi} agrees with OpenGL's.",
    "E3_note": "The lecture writes {lecture}, as the weight of the fog colour; OpenGL uses {gl}, "
    "as the weight of the pixel's colour. As written it is inverted: nearby objects are fully "
    "fogged.",
    "inactive_fog": "Fog is off ({gl}).",
    # Blending
    "blend_text": "Source {src}: the new colour; destination {dst}: the colour already on "
    "screen; {sigma} and {delta}: the source and destination blend factors.",
    "blend_clamp": "The result is clamped to [0, 1] and stored in 8 bits.",
    "blend_object": "Object **{name}**, {gl}:",
    "blend_order": "The order in which transparent objects are drawn matters: opaque ones "
    "first, then {gl} and the transparent ones back to front.",
    "inactive_blend": "Blending is off ({gl}).",
    # The pixel record (issue 10): where the numbers come from
    "at_provoking": "**At the provoking vertex** (the triangle's vertex {k}; GL takes the last, "
    "and the whole triangle has its colour):",
    "at_centroid": "**At the triangle's centroid**, with the face normal (E8, the lecture's flat "
    "shading):",
    "gouraud_no_lighting": "With Gouraud shading there is no lighting computation inside the "
    "triangle: the equation is solved at the vertices and their colours are interpolated.",
    "scan_vertices_I": "The vertices' colours, sorted by screen y (1 = top):",
    "scan_vertices_N": "The vertices' normals, sorted by screen y (1 = top):",
    "scan_line": "The scan line {ys}; point a on edge {edge}, point b on edge 1-3:",
    "scan_step": "Incrementally, {d}: {n} steps from the pixel at {x0}, reaching {got}.",
    "scan_perspective_I": "Interpolation is perspective-correct: the pixel's weights are {w}, "
    "the screen-space ones {lam}; the colour is {v}, and its difference from the screen-space "
    "formula {d}.",
    "scan_perspective_N": "Interpolation is perspective-correct: the pixel's weights are {w}, "
    "the screen-space ones {lam}; the normal is {v}, and its difference from the screen-space "
    "formula {d}.",
    "scan_screen_I": "Screen-space interpolation: {v} is the pixel's colour before fog.",
    "scan_screen_N": "Screen-space interpolation: {v} is the pixel's normal before "
    "normalizing.",
    "scan_phong_n": "Normalized, {n}; the lighting equation is solved at this pixel with that "
    "normal.",
    "scan_none_clipped": "The near or far plane clips the triangle: its screen corners are not "
    "the original vertices, so the scanline numbers are not shown.",
    "scan_none_degenerate": "The triangle is a line at this pixel (x_a = x_b): the scanline "
    "formulas divide by zero.",
    "at_provoking_short": "**At the provoking vertex (vertex {k}):**",
    "at_centroid_short": "**At the triangle's centroid (E8):**",
}

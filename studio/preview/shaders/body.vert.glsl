// Instanced body segments, props and the floor: one unit mesh per kind, one model matrix per
// instance. A capsule's upper half (in_cap = 1) is lifted by the instance's length along its
// +Y. Lit per vertex (shade() of lighting.glsl): the software rasteriser the preview must run
// on spends most of a frame in per-pixel lighting, and the meshes are fine enough for Gouraud.
uniform mat4 u_view_proj;

in vec3 in_position;
in vec3 in_normal;
in float in_cap;
in mat4 in_model;
in vec4 in_scale_len;
in vec4 in_color;

out vec3 v_world;
out vec3 v_lit;
flat out float v_pattern;

void main() {
    vec3 local = in_position * in_scale_len.xyz + vec3(0.0, in_cap * in_scale_len.w, 0.0);
    vec4 world = in_model * vec4(local, 1.0);
    vec3 normal = normalize(mat3(in_model) * (in_normal / max(in_scale_len.xyz, vec3(1e-6))));
    float shininess = in_color.a > 0.5 ? 0.0 : 0.2;
    v_world = world.xyz;
    v_lit = shade(in_color.rgb, normal, world.xyz, shininess);
    v_pattern = in_color.a;
    gl_Position = u_view_proj * world;
}

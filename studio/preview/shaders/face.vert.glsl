// The face: rest mesh + the atomic parameters' displacement fields (uploaded once, a texture
// of P columns by V rows) weighted by the per-frame parameter values: visemes and expressions
// as vertex morphs.
#define MAX_PARAMETERS 64
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform sampler2D u_fields;
uniform int u_count;
uniform float u_weights[MAX_PARAMETERS];

in vec3 in_position;
in vec3 in_color;

out vec3 v_world;
out vec3 v_color;

void main() {
    vec3 p = in_position;
    for (int k = 0; k < u_count; k++) {
        float w = u_weights[k];
        if (w != 0.0) {
            p += w * texelFetch(u_fields, ivec2(k, gl_VertexID), 0).xyz;
        }
    }
    vec4 world = u_model * vec4(p, 1.0);
    v_world = world.xyz;
    v_color = in_color;
    gl_Position = u_view_proj * world;
}

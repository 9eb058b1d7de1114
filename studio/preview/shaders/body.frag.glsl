// Body segments, props and the floor (v_pattern 1: the floor's half-metre checks).
in vec3 v_world;
in vec3 v_lit;
flat in float v_pattern;

out vec4 f_color;

void main() {
    vec3 color = v_lit;
    if (v_pattern > 0.5) {
        float check = mod(floor(v_world.x * 2.0) + floor(v_world.z * 2.0), 2.0);
        color *= mix(0.88, 1.0, check);
    }
    f_color = vec4(color, 1.0);
}

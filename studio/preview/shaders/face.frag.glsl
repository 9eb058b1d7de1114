// The face, flat-shaded from screen-space derivatives so the morphed surface is lit as it is.
in vec3 v_world;
in vec3 v_color;

out vec4 f_color;

void main() {
    vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
    f_color = vec4(shade(v_color, n, v_world, 0.1), 1.0);
}

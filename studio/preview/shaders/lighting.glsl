// Three-point lighting shared by the fragment shaders: Lambert + a little Blinn-Phong
// specular per light (colour already multiplied by intensity), plus an ambient term.
// No pow(): on a software rasteriser (llvmpipe) it costs more than the rest of the shader, so
// the highlight is a power of 32 by squaring and the display curve is a square root.
uniform vec3 u_eye;
uniform vec3 u_light_position[3];
uniform vec3 u_light_color[3];
uniform vec3 u_ambient;

vec3 shade(vec3 base, vec3 n, vec3 p, float shininess) {
    vec3 v = normalize(u_eye - p);
    if (dot(n, v) < 0.0) {
        n = -n;  // open meshes (the face) are lit from the side the camera sees
    }
    vec3 color = u_ambient * base;
    for (int i = 0; i < 3; i++) {
        vec3 l = normalize(u_light_position[i] - p);
        float diffuse = max(dot(n, l), 0.0);
        float s = max(dot(n, normalize(l + v)), 0.0);
        s *= s; s *= s; s *= s; s *= s; s *= s;
        color += u_light_color[i] * (base * diffuse + vec3(shininess * s * step(0.0, diffuse)));
    }
    return sqrt(clamp(color, 0.0, 1.0));
}

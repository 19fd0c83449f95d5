// Phong shading terms (Phong 1975, with the Blinn half vector as the
// assignment writes it). All vectors unit length; n faces the viewer.
#ifndef RT_SHADING_GLSL
#define RT_SHADING_GLSL

vec3 ambientTerm(vec3 ka, vec3 ambientIntensity) { return ka * ambientIntensity; }

// Diffuse k_d I max(0, n·l) plus specular k_s I max(0, n·h)^α, h = normalize(v + l).
// Lights behind the surface (n·l <= 0) contribute nothing.
vec3 phongDirectTerm(vec3 n, vec3 l, vec3 v, vec3 kd, vec3 ks, float shininess, vec3 intensity) {
    float nDotL = dot(n, l);
    if (!(nDotL > 0.0)) return vec3(0.0);
    vec3 h = normalize(v + l);
    float nDotH = max(0.0, dot(n, h));
    // pow(0, 0) is undefined in GLSL; x^0 = 1 is the limit the model means.
    float highlight = shininess > 0.0 ? pow(nDotH, shininess) : 1.0;
    return intensity * (kd * nDotL + ks * highlight);
}

#endif

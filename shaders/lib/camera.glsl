// Pinhole camera: one ray through the centre of pixel (i, j), column i from the
// left, row j from the top. rightScaled = right·tan(fov/2)·W/H, upScaled = up'·tan(fov/2).
#ifndef RT_CAMERA_GLSL
#define RT_CAMERA_GLSL

vec3 primaryRayDirection(uvec2 pixel, uvec2 imageSize, vec3 forward, vec3 rightScaled, vec3 upScaled) {
    float sx = 2.0 * (float(pixel.x) + 0.5) / float(imageSize.x) - 1.0;
    float sy = 1.0 - 2.0 * (float(pixel.y) + 0.5) / float(imageSize.y);
    return normalize(forward + sx * rightScaled + sy * upScaled);
}

#endif

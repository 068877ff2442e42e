// Central differences of trilinear samples one voxel either side, in world units.
uniform vec3 uGradientScale;  // texel scale / (2 * spacing)

vec3 gradientAt(Brick b, vec3 p) {
  return vec3(sampleBrick(b, p + vec3(1.0, 0.0, 0.0)) - sampleBrick(b, p - vec3(1.0, 0.0, 0.0)),
              sampleBrick(b, p + vec3(0.0, 1.0, 0.0)) - sampleBrick(b, p - vec3(0.0, 1.0, 0.0)),
              sampleBrick(b, p + vec3(0.0, 0.0, 1.0)) - sampleBrick(b, p - vec3(0.0, 0.0, 1.0))) * uGradientScale;
}

// |g| without the underflow of length() for tiny gradients (|g|^2 below FLT_MIN).
float safeLength(vec3 g) {
  float m = max(abs(g.x), max(abs(g.y), abs(g.z)));
  return m > 0.0 ? m * length(g / m) : 0.0;
}

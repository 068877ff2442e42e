// Central differences of trilinear samples one voxel either side, in world units.
uniform vec3 uGradientScale;  // texel scale / (2 * spacing)

vec3 gradientAt(Brick b, vec3 p) {
  return vec3(sampleBrick(b, p + vec3(1.0, 0.0, 0.0)) - sampleBrick(b, p - vec3(1.0, 0.0, 0.0)),
              sampleBrick(b, p + vec3(0.0, 1.0, 0.0)) - sampleBrick(b, p - vec3(0.0, 1.0, 0.0)),
              sampleBrick(b, p + vec3(0.0, 0.0, 1.0)) - sampleBrick(b, p - vec3(0.0, 0.0, 1.0))) * uGradientScale;
}

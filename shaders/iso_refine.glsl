// The iso surface between the previous sample (below) and the first at or above the iso value:
// ISO_REFINEMENT bisection steps. Positions in bricks not in the cache are below the iso value.
uniform float uIsoTexel;  // the iso value as a texel value
uniform vec3 uIsoColour;  // the TF colour at the iso value (white without a TF)

bool aboveIso(vec3 p) {
  Brick b = brickAt(p);
  return b.resident && sampleBrick(b, p) >= uIsoTexel;
}

// Ray parameter of the surface in [tBelow, tAbove]; p(t) = p0 + t * d in index space.
float refineIso(vec3 p0, vec3 d, float tBelow, float tAbove) {
  for (int i = 0; i < ISO_REFINEMENT; ++i) {
    float mid = 0.5 * (tBelow + tAbove);
    if (aboveIso(p0 + mid * d)) tAbove = mid; else tBelow = mid;
  }
  return tAbove;
}

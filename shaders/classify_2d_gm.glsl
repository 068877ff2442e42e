// The 2D transfer function, density x gradient magnitude (gm2d, gm2d-shaded; thesis §3.3.2):
// 256 x 256 straight RGBA entries (x: the density bin, y: the gradient-magnitude bin), each at
// its bin centre, so the bilinear lookup's texture coordinate is the normalized value itself
// (entry i at (i + 0.5) / 256, clamped to the edge entries).
uniform sampler2D uTransfer2D;
uniform float uDensityScale, uDensityBias;  // normalized density = texel value * scale + bias

// texel: the sample's texel value; g: |gradient| / gradientMax.
vec4 classify2d(float texel, float g) {
  float t = clamp(texel * uDensityScale + uDensityBias, 0.0, 1.0);
  return texture(uTransfer2D, vec2(t, clamp(g, 0.0, 1.0)));
}

#pragma ctvdb section classify
// Classified by density and gradient magnitude; the clip layer only replaces the normal.
c = classify2d(texel, safeLength(gradientAt(b, p)) * uGradientMaxInv);
if (!(c.a > 0.0)) continue;

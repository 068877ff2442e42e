// Pre-integrated classification (dvr, dvr-shaded with pre-integration; Engel et al. 2001): the
// 256 x 256 table of the 1D TF integrated over a segment of one step (gpu/preintegration.h),
// x the front's normalized density, y the back's, entry i at i / 255 like the 1D table.
// Premultiplied colour; the opacity already holds the step, so it is composited without opacity
// correction, and the specular highlight scales with the opacity (shade_phong.glsl).
uniform sampler2D uPreintegrated;
uniform float uDensityScale, uDensityBias;  // normalized density = texel value * scale + bias

float normalizedDensity(float texel) { return clamp(texel * uDensityScale + uDensityBias, 0.0, 1.0); }

vec4 classifySegment(float tFront, float tBack) {
  return texture(uPreintegrated, vec2(tFront, tBack) * (255.0 / 256.0) + 0.5 / 256.0);
}

void compositeSegment(inout vec4 acc, vec4 c) {
  acc.rgb += (1.0 - acc.a) * c.rgb;
  acc.a += (1.0 - acc.a) * c.a;
}

// The weight of the specular term for colour c: premultiplied, its opacity.
float specularWeight(vec4 c) { return c.a; }

#pragma ctvdb section setup
// The last sample classified and its normalized density. A segment starts at the previous
// sample when that one was classified; after a skip it starts at the sample itself (the segment
// into a skipped cell is invisible).
float tPrev = 0.0;
int kPrev = -2;

#pragma ctvdb section classify
float tBack = normalizedDensity(texel);
bool prevValid = kPrev == k - 1;
c = classifySegment(prevValid ? tPrev : tBack, tBack);
// Shading takes the gradient at the segment's midpoint (its own brick: rarely another one).
if (prevValid) {
  pShade = p - (0.5 * uStep) * d;
  bShade = brickAt(pShade);
  if (!bShade.resident) {
    pShade = p;
    bShade = b;
  }
}
tPrev = tBack;
kPrev = k;
if (!(c.a > 0.0)) continue;

#pragma ctvdb section composite
compositeSegment(acc, c);

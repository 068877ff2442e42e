// Pre-integrated classification (Engel et al. 2001): the 256 x 256 table of the 1D TF integrated
// over a segment of one step (gpu/preintegration.h), x the front's normalized density, y the
// back's, entry i at i / 255 like the 1D table. Premultiplied colour; the opacity already holds
// the step, so it is composited without opacity correction.
layout(binding = 7) uniform sampler2D uPreintegrated;
uniform float uDensityScale, uDensityBias;  // normalized density = texel value * scale + bias

float normalizedDensity(float texel) { return clamp(texel * uDensityScale + uDensityBias, 0.0, 1.0); }

vec4 classifySegment(float tFront, float tBack) {
  return texture(uPreintegrated, vec2(tFront, tBack) * (255.0 / 256.0) + 0.5 / 256.0);
}

void compositeSegment(inout vec4 acc, vec4 c) {
  acc.rgb += (1.0 - acc.a) * c.rgb;
  acc.a += (1.0 - acc.a) * c.a;
}

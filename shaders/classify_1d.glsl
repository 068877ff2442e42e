// The 1D transfer function (dvr, dvr-shaded, gm-modulated): 256 RGBA entries, linear between
// entry centres.
uniform sampler1D uTransfer;
uniform float uDensityScale, uDensityBias;  // normalized density = texel value * scale + bias

vec4 classify(float texel) {
  float t = clamp(texel * uDensityScale + uDensityBias, 0.0, 1.0);
  return texture(uTransfer, t * (255.0 / 256.0) + 0.5 / 256.0);
}

#pragma ctvdb section classify
c = classify(texel);
if (!(c.a > 0.0)) continue;

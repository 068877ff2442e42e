// Front-to-back compositing, colour premultiplied, with opacity correction for the step length.
uniform float uStepVoxels;

void compositeSample(inout vec4 acc, vec3 rgb, float alpha) {
  if (alpha <= 0.0) return;
  float a = alpha >= 1.0 ? 1.0 : 1.0 - pow(1.0 - alpha, uStepVoxels);
  acc.rgb += (1.0 - acc.a) * a * rgb;
  acc.a += (1.0 - acc.a) * a;
}

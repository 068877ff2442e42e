// The 3x3x3 Sobel operator on trilinear samples at the 26 offsets {-1,0,1}^3 around p, in world
// units: g_x = sum w(dy) w(dz) (v(+1,dy,dz) - v(-1,dy,dz)) / 16 * texel scale / (2 spacing_x),
// w(0) = 2, w(+-1) = 1 (a linear ramp gives the central difference). The offsets stay within a
// brick's apron, like the central differences'.
uniform vec3 uGradientScale;  // texel scale / (2 * spacing)

vec3 gradientAt(Brick b, vec3 p) {
  vec3 g = vec3(0.0);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        vec3 o = vec3(float(dx), float(dy), float(dz));
        vec3 w = vec3(2.0) - abs(o);  // the smoothing weights per axis
        g += o * vec3(w.y * w.z, w.x * w.z, w.x * w.y) * sampleBrick(b, p + o);
      }
  return g * (uGradientScale / 16.0);
}

// |g| without the underflow of length() for tiny gradients (|g|^2 below FLT_MIN).
float safeLength(vec3 g) {
  float m = max(abs(g.x), max(abs(g.y), abs(g.z)));
  return m > 0.0 ? m * length(g / m) : 0.0;
}

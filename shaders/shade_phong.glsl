// Two-sided Phong with a headlight: light = view direction, so the half vector is the light.
uniform vec4 uLight;  // ka, kd, ks, shininess

vec3 shadePhong(vec3 rgb, vec3 normal, bool hasNormal, vec3 viewDir) {
  if (!hasNormal) return rgb * uLight.x;
  float nl = abs(dot(normal, viewDir));
  return rgb * (uLight.x + uLight.y * nl) + vec3(uLight.z * pow(nl, uLight.w));
}

// The same for a premultiplied colour of opacity a (pre-integration): the specular term scales with a.
vec3 shadePhongPremultiplied(vec3 rgb, float a, vec3 normal, bool hasNormal, vec3 viewDir) {
  if (!hasNormal) return rgb * uLight.x;
  float nl = abs(dot(normal, viewDir));
  return rgb * (uLight.x + uLight.y * nl) + vec3(a * uLight.z * pow(nl, uLight.w));
}

// Normal = -gradient / |gradient|; none for a zero gradient. Scaled by the largest component
// first: the squared length of a gradient below about 1e-19 underflows in float, which would
// leave a real (if tiny) gradient without a normal.
bool normalFromGradient(vec3 g, out vec3 n) {
  float m = max(abs(g.x), max(abs(g.y), abs(g.z)));
  if (!(m > 0.0)) {
    n = vec3(0.0);
    return false;
  }
  vec3 s = g / m;
  n = -s / length(s);
  return true;
}

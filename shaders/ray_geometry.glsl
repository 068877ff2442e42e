// The camera's rays and the ray/box intersection, as gpu/frame_geometry.cpp computes them.
uniform vec3 uEye, uForward, uRight, uUp;
uniform float uTanHalfFovY, uAspect;
uniform ivec2 uViewport;      // width, height
uniform vec3 uBoxMin, uBoxMax; // world: the volume's box, or its intersection with the clip box
// World, within uBoxMin/uBoxMax: the box of the leaves that can make a sample visible (a voxel to
// spare), the ray box itself without skipping. A ray that misses it shows the background.
uniform vec3 uOccupiedMin, uOccupiedMax;

// Pixel (x, y), y = 0 the top row.
vec3 rayDirection(int x, int y) {
  float sx = ((float(x) + 0.5) / float(uViewport.x) * 2.0 - 1.0) * uTanHalfFovY * uAspect;
  float sy = (1.0 - (float(y) + 0.5) / float(uViewport.y) * 2.0) * uTanHalfFovY;
  return normalize(uForward + sx * uRight + sy * uUp);
}

// [t0, t1] with t0 >= 0; entryAxis -1 when the ray starts inside, else the entry face's axis and
// entrySign its outward normal's sign.
bool intersectBox(vec3 o, vec3 d, vec3 lo, vec3 hi, out float t0, out float t1, out int entryAxis, out float entrySign) {
  float tNear = -3.0e38, tFar = 3.0e38;
  entryAxis = -1;
  entrySign = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (abs(d[a]) < 1e-30) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    float s = -1.0;
    if (ta > tb) {
      float tmp = ta; ta = tb; tb = tmp;
      s = 1.0;
    }
    if (ta > tNear) {
      tNear = ta;
      entryAxis = a;
      entrySign = s;
    }
    tFar = min(tFar, tb);
  }
  if (tNear > tFar || tFar < 0.0) return false;
  if (tNear < 0.0) {
    tNear = 0.0;
    entryAxis = -1;
    entrySign = 0.0;
  }
  t0 = tNear;
  t1 = tFar;
  return true;
}

// Empty-space skipping (thesis §3.3.1): leaves (8^3) the transfer function leaves invisible, and
// bricks not in the cache, are stepped over to the first sample past them. The samples skipped
// would have added nothing, so the image does not change. A ray in an empty leaf steps over the
// cube of empty leaves around it (gpu/leaf_distance.h): 2D - 1 leaves a side, D the leaf's
// chessboard distance to the nearest active leaf. LEAF_LOG2: log2 of the leaf's side (3), from
// gpu/leaf_size.h.
uniform usampler3D uOccupancy;  // one texel a leaf: 0 active, else D (capped)

ivec3 leafOf(vec3 p) { return ivec3(floor(clamp(p, vec3(0.0), uDims - 1.0))) >> LEAF_LOG2; }

// Where the ray p0 + t / invD leaves the cube of leaves [leaf - r, leaf + r]: cellExit's bound
// for a cube r leaves wider on each side (r = 0: the leaf's own exit, as cellExit gives it).
float emptyCubeExit(vec3 p0, vec3 invD, ivec3 leaf, float r) {
  float side = float(1 << LEAF_LOG2);
  vec3 lo = (vec3(leaf) - r) * side;
  vec3 bound = lo + step(vec3(0.0), invD) * (2.0 * r + 1.0) * side;
  vec3 t = (bound - p0) * invD;
  return min(t.x, min(t.y, t.z));
}

// The index of the first sample t0 + (k' + j) * step at or past tExit, and past sample k.
int firstSampleAfter(float tExit, float t0, float stepLength, float j, int k) {
  return max(k + 1, int(ceil((tExit - t0) / stepLength - j)));
}

#pragma ctvdb section setup
float leafExit = -1.0;  // the leaf of the last sample (and b its brick), until the ray leaves its box

#pragma ctvdb section sample
if (t >= leafExit) {  // a new leaf (a new brick starts with one): its brick, then the leaf
  b = brickAt(p);
  if (!b.resident) {
    k = firstSampleAfter(cellExit(p0, invD, p, uBrickVoxels), t0, uStep, j, k) - 1;
    continue;
  }
  ivec3 leaf = leafOf(p);
  uint distance = texelFetch(uOccupancy, leaf, 0).r;
  if (distance != 0u) {
    k = firstSampleAfter(emptyCubeExit(p0, invD, leaf, float(distance - 1u)), t0, uStep, j, k) - 1;
    leafExit = -1.0;
    continue;
  }
  leafExit = cellExit(p0, invD, p, float(1 << LEAF_LOG2));
}

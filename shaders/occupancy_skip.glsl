// Empty-space skipping (thesis §3.3.1): leaves (8^3) the transfer function leaves invisible, and
// bricks not in the cache, are stepped over to the first sample past them. The samples skipped
// would have added nothing, so the image does not change. A ray in an empty leaf steps over the
// cube of empty leaves around it (gpu/leaf_distance.h): 2D - 1 leaves a side, D the leaf's
// chessboard distance to the nearest active leaf. LEAF_LOG2: log2 of the leaf's side (3), from
// gpu/leaf_size.h.
uniform usampler3D uOccupancy;  // one texel a leaf: 0 active, else D (capped)

ivec3 leafOf(vec3 p) { return ivec3(floor(clamp(p, vec3(0.0), uDims - 1.0))) >> LEAF_LOG2; }

// Where the ray p0 + t / invD leaves the box [lo, lo + size] (cellExit's last steps).
float boxExit(vec3 p0, vec3 invD, vec3 lo, float size) {
  vec3 bound = lo + step(vec3(0.0), invD) * size;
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
// At a new leaf (a new brick starts with one): its brick, then the leaf. One box to leave, the
// one branch it takes: the brick when it is not in the cache, else the cube of empty leaves
// around an empty leaf (2D - 1 leaves a side), else the leaf itself, to sample through. (llvmpipe
// runs every branch at every sample, so the three cases share one exit and one step.)
if (t >= leafExit) {
  b = brickAt(p);
  ivec3 leaf = leafOf(p);
  uint distance = texelFetch(uOccupancy, leaf, 0).r;
  float side = float(1 << LEAF_LOG2);
  float r = distance != 0u ? float(distance - 1u) : 0.0;
  vec3 lo = (vec3(leaf) - r) * side;
  float size = (2.0 * r + 1.0) * side;
  if (!b.resident) {
    lo = vec3(b.id) * uBrickVoxels;  // the brick's cell, as brickAt found it
    size = uBrickVoxels;
  }
  float tExit = boxExit(p0, invD, lo, size);
  if (!b.resident || distance != 0u) {
    k = firstSampleAfter(tExit, t0, uStep, j, k) - 1;
    continue;
  }
  leafExit = tExit;
}

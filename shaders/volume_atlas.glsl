// The brick cache: the page table maps a brick to its slot in the atlas (w = 0: not resident) and
// the level of detail it is shown at (w = 1 + level): a level-L slot holds a brick of the scan
// downsampled 2^L times per axis, covering 2^L bricks per axis, with the level's voxel centres at
// scan positions 2^L * c + (2^L - 1) / 2, so position p reads the level's coordinate
// (p + 0.5) / 2^L - 0.5.
// Each slot holds the brick plus an apron of APRON voxels, so a trilinear sample and the samples
// one voxel either side (the gradient) read only the slot of the brick the position lies in.
// Positions are in index space: voxel (i,j,k)'s centre at (i,j,k).
uniform sampler3D uAtlas;
uniform usampler3D uPageTable;
uniform vec3 uAtlasSize;     // texels
uniform vec3 uDims;          // the scan's voxels per axis
uniform float uBrickVoxels;  // voxels per brick side
uniform float uSlotStride;   // brick + 2 aprons

struct Brick {
  bool resident;
  ivec3 id;
  vec3 base;       // atlas texel coordinate of index-space position 0
  float invScale;  // 1 / 2^level
};

Brick brickAt(vec3 p) {
  vec3 pc = clamp(p, vec3(0.0), uDims - 1.0);
  Brick b;
  b.id = ivec3(floor(pc / uBrickVoxels));
#ifdef ATLAS_IDENTITY
  // The identity layout (gpu/brick_atlas.h): every brick resident at level 0 in the slot of its
  // own index, which is what the page table holds; the same base, bit for bit, with no fetch.
  b.resident = true;
  b.invScale = 1.0;
  b.base = vec3(b.id) * (uSlotStride - uBrickVoxels) + (float(APRON) + 0.5);
#else
  uvec4 e = texelFetch(uPageTable, b.id, 0);
  b.resident = e.w != 0u;
  int level = max(int(e.w) - 1, 0);
  b.invScale = 1.0 / float(1 << level);
  b.base = vec3(e.xyz) * uSlotStride + float(APRON) + 0.5 - vec3(b.id >> level) * uBrickVoxels +
           (0.5 * b.invScale - 0.5);
#endif
  return b;
}

// The texel value (GL-normalized) at p, trilinear; p within the brick or its apron.
float sampleBrick(Brick b, vec3 p) {
  return texture(uAtlas, (b.base + p * b.invScale) / uAtlasSize).r;
}

// The ray parameter where the index-space ray p0 + t / invD leaves the cell of side `size`
// (a brick or a leaf) holding p; positions are clamped to the scan like brickAt's.
float cellExit(vec3 p0, vec3 invD, vec3 p, float size) {
  vec3 lo = floor(clamp(p, vec3(0.0), uDims - 1.0) / size) * size;
  vec3 bound = lo + step(vec3(0.0), invD) * size;
  vec3 t = (bound - p0) * invD;
  return min(t.x, min(t.y, t.z));
}

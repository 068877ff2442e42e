// The LH transfer function (lh, lh-shaded; thesis §3.4.2): the 2D table (as classify_2d_gm.glsl's)
// at (normalized first LH value, normalized second LH value). The LH pair is one dense 3D texture
// (not bricked), GL_LINEAR with clamp to edge: at full resolution voxel (i,j,k) at texture
// coordinate ((i,j,k) + 0.5) / dims, so the lookup is trilinear exactly like the density. Within
// the GPU budget it may be 2^L times coarser per axis (gpu/aux_levels.h: coarse voxel c covers
// the scan's voxels 2^L c .. 2^L c + 2^L - 1): the same coordinate with uLhDims = 2^L * its dims.
// RG32F holds the values as read; RG16 the values normalized over the scan's range (uLhNormalize
// then (1, 0)).
uniform sampler2D uTransfer2D;
uniform sampler3D uLhPair;
uniform vec2 uLhNormalize;  // normalized value = texel * x + y (the scan's value range)
uniform vec3 uLhDims;       // 2^level * the texture's dims (= uDims at full resolution)

vec4 classifyLh(vec3 p) {
  vec2 v = texture(uLhPair, (p + 0.5) / uLhDims).rg;
  return texture(uTransfer2D, clamp(v * uLhNormalize.x + uLhNormalize.y, 0.0, 1.0));
}

#pragma ctvdb section classify
c = classifyLh(p);
if (!(c.a > 0.0)) continue;

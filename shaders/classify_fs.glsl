// The feature-size transfer function (fs, fs-shaded; thesis §3.5.2): the size bin of the nearest
// voxel (a dense R8UI 3D texture of FeatureSize::sizeBin, read with texelFetch: 0 untagged,
// 1..254 a pore size, 255 too big). Pores take the 2D table at (normalized density, the bin's row
// centre), everything else the 1D table. Within the GPU budget the bins may be 2^L times coarser
// per axis (gpu/aux_levels.h: the largest pore bin of the voxels covered): the scan's voxel v
// reads coarse voxel v >> L.
uniform sampler1D uTransfer;
uniform sampler2D uTransfer2D;
uniform usampler3D uSizeBins;
uniform float uDensityScale, uDensityBias;  // normalized density = texel value * scale + bias
uniform int uSizeBinLevel;                  // L: 0 at full resolution

vec4 classifyFs(float texel, vec3 p) {
  float t = clamp(texel * uDensityScale + uDensityBias, 0.0, 1.0);
  ivec3 v = clamp(ivec3(floor(clamp(p, vec3(-1.0), uDims) + 0.5)), ivec3(0), ivec3(uDims) - 1);
  uint bin = texelFetch(uSizeBins, v >> uSizeBinLevel, 0).r;
  if (bin >= 1u && bin <= 254u) return texture(uTransfer2D, vec2(t, (float(bin) + 0.5) / 256.0));
  return texture(uTransfer, t * (255.0 / 256.0) + 0.5 / 256.0);
}

#pragma ctvdb section classify
c = classifyFs(texel, p);
if (!(c.a > 0.0)) continue;

// The LH transfer function (thesis §3.4.2): the 2D table (as classify_2d_gm.glsl's, binding 4) at
// (normalized first LH value, normalized second LH value). The LH pair is one dense RG32F 3D
// texture of the values as read (not bricked), GL_LINEAR with clamp to edge: voxel (i,j,k) at
// texture coordinate ((i,j,k) + 0.5) / dims, so the lookup is trilinear exactly like the density.
layout(binding = 4) uniform sampler2D uTransfer2D;
layout(binding = 5) uniform sampler3D uLhPair;
uniform vec2 uLhNormalize;  // normalized value = value * x + y (the scan's value range)

vec4 classifyLh(vec3 p) {
  vec2 v = texture(uLhPair, (p + 0.5) / uDims).rg;
  return texture(uTransfer2D, clamp(v * uLhNormalize.x + uLhNormalize.y, 0.0, 1.0));
}

// Central differences precomputed per voxel (gpu/brick_atlas.h, setGradients): the gradient
// atlas holds v(+1) - v(-1) along each axis in the volume atlas's slots, so one trilinear fetch
// at the sample's atlas coordinate is gradient.glsl's six, in world units.
uniform sampler3D uGradientAtlas;
uniform float uGradientTexelScale;  // what the texels were divided by (BrickAtlas::gradientTexelScale)
uniform vec3 uGradientScale;        // texel scale / (2 * spacing)

vec3 gradientAt(Brick b, vec3 p) {
  return texture(uGradientAtlas, (b.base + p * b.invScale) / uAtlasSize).xyz * uGradientTexelScale * uGradientScale;
}

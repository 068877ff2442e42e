// Single-pass raycasting (thesis §3.1): one ray per pixel through the (clipped) box, samples at
// t0 + (k + j) * step while t <= t1. The mode and the features are #defines set by
// gpu/raycast_program.cpp: MODE_ISO | MODE_DVR | MODE_DVR_SHADED | MODE_GM_MODULATED | MODE_GM2D
// | MODE_LH | MODE_FS (with USE_SHADING: gm2d-shaded, lh-shaded, fs-shaded);
// USE_GRADIENT, USE_SHADING, USE_SKIPPING, USE_CLIP_BOX, USE_ILLUMINATED_CLIP, USE_JITTER,
// USE_PREINTEGRATION (dvr, dvr-shaded).
// The details follow gpu/reference_raycaster.cpp's notes.
uniform vec3 uOrigin, uSpacing;  // world position of voxel (0,0,0)'s centre; world units per voxel
uniform float uStep;             // world units
uniform float uEarlyTermination;
uniform vec4 uBackground;
uniform float uGradientMaxInv;   // gm-modulated, gm2d: 1 / the scan's largest gradient magnitude (0: none)

out vec4 fragColour;

// The shading normal at t: the clip face's in the illuminated layer, else from the gradient.
// inLayer tells the caller that the layer decided it.
#ifdef USE_SHADING
bool shadingNormal(Brick b, vec3 p, float t, float t0, int entryAxis, float entrySign, out vec3 n,
                   out bool inLayer, out float gradientLength) {
  inLayer = false;
  gradientLength = 0.0;
#ifdef USE_ILLUMINATED_CLIP
  if (clipFaceNormal(entryAxis, entrySign, t, t0, n)) {
    inLayer = true;
    return true;
  }
#endif
  vec3 g = gradientAt(b, p);
  gradientLength = safeLength(g);
  return normalFromGradient(g, n);
}
#endif

void main() {
  int x = int(gl_FragCoord.x), y = uViewport.y - 1 - int(gl_FragCoord.y);
  vec3 dir = rayDirection(x, y);
  vec4 acc = vec4(0.0);
  float t0, t1, entrySign;
  int entryAxis;
  if (intersectBox(uEye, dir, uBoxMin, uBoxMax, t0, t1, entryAxis, entrySign)) {
    float j = 0.0;
#ifdef USE_JITTER
    j = jitterOffset(x, y);
#endif
    vec3 p0 = (uEye - uOrigin) / uSpacing;  // the ray in index space: p0 + t * d
    vec3 d = dir / uSpacing;
    vec3 invD = 1.0 / mix(d, vec3(1e-30), equal(d, vec3(0.0)));
#ifdef MODE_ISO
    int hitK = -1;
#endif
    // The brick (and with skipping, the leaf) of the last sample, until the ray leaves its box.
    Brick b;
    float brickExit = -1.0;
#ifdef USE_PREINTEGRATION
    // The previous sample's normalized density; after a skip there is none (the segment into a
    // skipped cell is invisible) and the segment starts at the sample itself.
    float tPrev = 0.0;
    bool prevValid = false;
#define FORGET_PREVIOUS prevValid = false
#else
#define FORGET_PREVIOUS
#endif
#ifdef USE_SKIPPING
    float leafExit = -1.0;
#endif
    for (int k = 0;; ++k) {
      float t = t0 + (float(k) + j) * uStep;
      if (!(t <= t1)) break;
      vec3 p = p0 + t * d;
      if (t >= brickExit) {
        b = brickAt(p);
        brickExit = cellExit(p0, invD, p, uBrickVoxels);
#ifdef USE_SKIPPING
        if (!b.resident) {
          FORGET_PREVIOUS;
          k = firstSampleAfter(brickExit, t0, uStep, j, k) - 1;
          brickExit = -1.0;
          continue;
        }
#endif
      }
#ifdef USE_SKIPPING
      if (t >= leafExit) {
        leafExit = cellExit(p0, invD, p, 8.0);
        if (!leafOccupied(p)) {
          FORGET_PREVIOUS;
          k = firstSampleAfter(leafExit, t0, uStep, j, k) - 1;
          leafExit = -1.0;
          continue;
        }
      }
#else
      if (!b.resident) {
        FORGET_PREVIOUS;
        continue;
      }
#endif
      float texel = sampleBrick(b, p);
#ifdef MODE_ISO
      if (texel < uIsoTexel) continue;
      hitK = k;  // the hit is refined and lit after the loop: the loop stays small
      break;
#elif defined(MODE_GM2D)
      // Classified by density and gradient magnitude; the clip layer only replaces the normal.
      vec3 g = gradientAt(b, p);
      vec4 c = classify2d(texel, safeLength(g) * uGradientMaxInv);
      if (!(c.a > 0.0)) continue;
#ifdef USE_SHADING
      vec3 n = vec3(0.0);
      bool hasNormal = false;
#ifdef USE_ILLUMINATED_CLIP
      hasNormal = clipFaceNormal(entryAxis, entrySign, t, t0, n);
      if (!hasNormal)
#endif
        hasNormal = normalFromGradient(g, n);
      c.rgb = shadePhong(c.rgb, n, hasNormal, dir);
#endif
      compositeSample(acc, c.rgb, c.a);
      if (acc.a >= uEarlyTermination) break;
#elif defined(MODE_LH) || defined(MODE_FS)
      // Classified by the LH pair or the feature size; then GM modulation by the density gradient
      // (factor 1 in the illuminated clip layer, as gm-modulated).
#ifdef MODE_LH
      vec4 c = classifyLh(p);
#else
      vec4 c = classifyFs(texel, p);
#endif
      if (!(c.a > 0.0)) continue;
      bool inLayer = false;
      vec3 n = vec3(0.0);
#ifdef USE_ILLUMINATED_CLIP
      inLayer = clipFaceNormal(entryAxis, entrySign, t, t0, n);
#endif
      if (!inLayer) {
        vec3 g = gradientAt(b, p);
        c.a *= min(1.0, safeLength(g) * uGradientMaxInv);
        if (!(c.a > 0.0)) continue;
#ifdef USE_SHADING
        bool hasNormal = normalFromGradient(g, n);
        c.rgb = shadePhong(c.rgb, n, hasNormal, dir);
#endif
      }
#ifdef USE_SHADING
      else {
        c.rgb = shadePhong(c.rgb, n, true, dir);
      }
#endif
      compositeSample(acc, c.rgb, c.a);
      if (acc.a >= uEarlyTermination) break;
#else
#ifdef USE_PREINTEGRATION
      float tBack = normalizedDensity(texel);
      vec4 c = classifySegment(prevValid ? tPrev : tBack, tBack);
      // Shading takes the gradient at the segment's midpoint (its own brick: rarely another one).
      vec3 pShade = p;
      Brick bShade = b;
      if (prevValid) {
        pShade = p - (0.5 * uStep) * d;
        bShade = brickAt(pShade);
        if (!bShade.resident) {
          pShade = p;
          bShade = b;
        }
      }
      tPrev = tBack;
      prevValid = true;
#else
      vec4 c = classify(texel);
#endif
      if (!(c.a > 0.0)) continue;
#ifdef USE_SHADING
      vec3 n;
      bool inLayer;
      float gradientLength;
#ifdef USE_PREINTEGRATION
      bool hasNormal = shadingNormal(bShade, pShade, t, t0, entryAxis, entrySign, n, inLayer, gradientLength);
#else
      bool hasNormal = shadingNormal(b, p, t, t0, entryAxis, entrySign, n, inLayer, gradientLength);
#endif
#ifdef MODE_GM_MODULATED
      if (!inLayer) c.a *= min(1.0, gradientLength * uGradientMaxInv);
      if (!(c.a > 0.0)) continue;
#endif
#ifdef USE_PREINTEGRATION
      c.rgb = shadePhongPremultiplied(c.rgb, c.a, n, hasNormal, dir);
#else
      c.rgb = shadePhong(c.rgb, n, hasNormal, dir);
#endif
#endif
#ifdef USE_PREINTEGRATION
      compositeSegment(acc, c);
#else
      compositeSample(acc, c.rgb, c.a);
#endif
      if (acc.a >= uEarlyTermination) break;
#endif
    }
#ifdef MODE_ISO
    if (hitK >= 0) {
      float t = t0 + (float(hitK) + j) * uStep;
      float tHit = hitK > 0 ? refineIso(p0, d, t0 + (float(hitK - 1) + j) * uStep, t) : t;
      vec3 pHit = p0 + tHit * d;
      Brick bHit = brickAt(pHit);
      if (!bHit.resident) bHit = brickAt(p0 + t * d);
      vec3 n;
      bool inLayer;
      float gradientLength;
      bool hasNormal = shadingNormal(bHit, pHit, tHit, t0, entryAxis, entrySign, n, inLayer, gradientLength);
      acc = vec4(shadePhong(uIsoColour, n, hasNormal, dir), 1.0);
    }
#endif
  }
  fragColour = vec4(acc.rgb + (1.0 - acc.a) * uBackground.rgb * uBackground.a, acc.a + (1.0 - acc.a) * uBackground.a);
}

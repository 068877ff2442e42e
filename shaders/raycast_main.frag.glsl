// Single-pass raycasting (thesis §3.1), the main template: one ray per pixel through the
// (clipped) box, samples at t0 + (k + j) * step while t <= t1, stepped through the brick cache.
// What a mode does is not written here: the units gpu/raycast_program.cpp picks for the frame
// fill the hook points below (`#pragma ctvdb section HOOK` in a unit, composed by
// gpu/shader_composer.h), in the order the units are listed. README "Adding a render mode".
//
// The hooks, and what a unit may use and must leave there:
//   setup      before the first sample: the ray's own state (declare it here). In scope: x, y,
//              dir, t0, t1, entryAxis, entrySign (the clip face the ray enters by), j (the
//              jitter offset, 0 unless set here), p0, d (the ray in index space: p0 + t * d),
//              invD, acc (premultiplied RGBA, front to back), b, brickExit.
//   sample     (inner loop) per sample k at ray parameter t, index position p, b its brick
//              (with USE_SKIPPING the unit defining it looks b up: occupancy_skip.glsl, at each
//              leaf): may step over it (continue; k may move on). Bricks not in the cache are
//              stepped over after this hook.
//   classify   (inner loop) texel (the trilinear texel value at p) is known: set c (declared
//              here), the sample's colour (straight; pre-integration: premultiplied), and
//              continue when it is clear. May move the shading position bShade / pShade
//              (pre-integration: the segment's midpoint). May instead end the ray (iso: break).
//   shade      (outer loop, visible samples only) light and modulate c (may continue when it
//              becomes clear: the ray goes on at the next sample).
//   composite  add c to acc. The ray then ends when acc.a reaches uEarlyTermination.
//   post       after the last sample: may set acc (iso: the lit hit).
// The details follow gpu/reference_raycaster.cpp's notes.
uniform vec3 uOrigin, uSpacing;  // world position of voxel (0,0,0)'s centre; world units per voxel
uniform float uStep;             // world units
uniform float uEarlyTermination;
uniform vec4 uBackground;

out vec4 fragColour;

void main() {
  int x = int(gl_FragCoord.x), y = uViewport.y - 1 - int(gl_FragCoord.y);
  vec3 dir = rayDirection(x, y);
  vec4 acc = vec4(0.0);
  float t0, t1, entrySign;
  int entryAxis;
  // A ray that misses the occupied box shows the background, which the framebuffer was cleared
  // to: discarded before its first sample (llvmpipe then skips a block of such pixels whole,
  // where a branch would still run every statement of the ray for them).
  if (!intersectBox(uEye, dir, uOccupiedMin, uOccupiedMax, t0, t1, entryAxis, entrySign)) discard;
  if (intersectBox(uEye, dir, uBoxMin, uBoxMax, t0, t1, entryAxis, entrySign)) {
    float j = 0.0;
    vec3 p0 = (uEye - uOrigin) / uSpacing;  // the ray in index space: p0 + t * d
    vec3 d = dir / uSpacing;
    vec3 invD = 1.0 / mix(d, vec3(1e-30), equal(d, vec3(0.0)));
    // The brick of the last sample, until the ray leaves its box.
    Brick b;
    float brickExit = -1.0;
    #pragma ctvdb hook setup
    // Two loops: the inner one steps to the next sample the classification leaves visible, the
    // outer one shades and composites it. llvmpipe runs every statement of a loop body at every
    // iteration, taken or not (bench/RESULTS.md), so shading in the inner loop would cost every
    // clear sample a gradient; this way only the visible ones pay (the same image).
    int k = 0;
    float t, texel;
    vec3 p, pShade;
    Brick bShade;
    vec4 c;
    for (;; ++k) {
      bool visible = false;
      for (;; ++k) {
        t = t0 + (float(k) + j) * uStep;
        if (!(t <= t1)) break;
        p = p0 + t * d;
#ifndef USE_SKIPPING
        // The brick of the sample, looked up when the ray leaves the last one's. With skipping,
        // occupancy_skip.glsl looks it up with the leaf instead: one lookup branch, not two.
        if (t >= brickExit) {
          b = brickAt(p);
          brickExit = cellExit(p0, invD, p, uBrickVoxels);
        }
#endif
        #pragma ctvdb hook sample
        if (!b.resident) continue;
        texel = sampleBrick(b, p);
        bShade = b;  // where the sample is shaded
        pShade = p;
        #pragma ctvdb hook classify
        visible = true;
        break;
      }
      if (!visible) break;
      #pragma ctvdb hook shade
      #pragma ctvdb hook composite
      if (acc.a >= uEarlyTermination) break;
    }
    #pragma ctvdb hook post
  }
  fragColour = vec4(acc.rgb + (1.0 - acc.a) * uBackground.rgb * uBackground.a, acc.a + (1.0 - acc.a) * uBackground.a);
}

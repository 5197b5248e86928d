// The capture time conav-sim-robot's camera paints into each frame, read back from RGBA
// pixels (an ImageData's): 4 rows of 32 blocks of 8 x 8 px at the top left, the stamp's 64
// bits most significant first, then their complement. Written here from the strip's
// description (server/core/sensing/camera_simulator.h), not from its C++.
// Self-contained, so a page can run it too: page.evaluateOnNewDocument(`window.decodeStrip =
// ${decodeStrip}`).
export function decodeStrip(px, width) {
  const bits = [];
  for (let i = 0; i < 128; ++i) {
    const x = (i % 32) * 8 + 4, y = Math.floor(i / 32) * 8 + 4, k = 4 * (y * width + x);
    bits.push((px[k] + px[k + 1] + px[k + 2]) / 3 > 127 ? 1 : 0);
  }
  let stamp = 0n;
  for (let i = 0; i < 64; ++i) {
    if (bits[i] === bits[64 + i]) return null;  // A bit and its complement agree: a misread.
    stamp = (stamp << 1n) | BigInt(bits[i]);
  }
  return Number(stamp);  // Unix microseconds.
}

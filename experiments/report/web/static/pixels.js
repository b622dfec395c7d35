/* Pixel arithmetic of the report pages, free of the DOM (node loads it in the tests):
 * half floats to numbers, the study's tone map (scene.images.tonemap: 1 - exp(-exposure x),
 * then the sRGB encoding), the display of each effect kind as RGBA bytes, and colour-mapped
 * error maps. Exposure is in stops (EV): linear values are multiplied by 2^EV first.
 * Example: reportPixels.tonemap(0.5, 1.0) -> 0.6148 (the display value in [0, 1]). */
(function (root) {
  "use strict";

  const HALF = new Float32Array(65536);
  for (let bits = 0; bits < 65536; bits++) {
    const sign = bits & 0x8000 ? -1 : 1;
    const exponent = (bits >> 10) & 0x1f;
    const fraction = bits & 0x3ff;
    if (exponent === 0) HALF[bits] = sign * fraction * 2 ** -24;
    else if (exponent === 31) HALF[bits] = fraction ? NaN : sign * Infinity;
    else HALF[bits] = sign * (1 + fraction / 1024) * 2 ** (exponent - 15);
  }

  function decodeHalf(words) {
    const values = new Float32Array(words.length);
    for (let i = 0; i < words.length; i++) values[i] = HALF[words[i]];
    return values;
  }

  function srgbEncode(x) {
    x = Math.min(Math.max(x, 0), 1);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * x ** (1 / 2.4) - 0.055;
  }

  function tonemap(linear, exposure) {
    const x = Number.isFinite(linear) ? Math.max(linear, 0) : 0;
    return srgbEncode(1 - Math.exp(-exposure * x));
  }

  // One displayed value in [0, 1] of a buffer value, for the effect's kind.
  function displayValue(value, kind, gain, valueRange, exposure) {
    if (kind === "image") return tonemap(value * gain, exposure);
    if (kind === "geometry") return Math.min(Math.max(0.5 * (value + 1), 0), 1);
    return Math.min(Math.max(value * gain / valueRange, 0), 1);
  }

  // RGBA bytes of an image {w, h, c, values} at `ev` stops.
  function displayRGBA(image, kind, ev, valueRange, exposure) {
    const gain = 2 ** ev;
    const out = new Uint8ClampedArray(image.w * image.h * 4);
    for (let p = 0; p < image.w * image.h; p++) {
      for (let k = 0; k < 3; k++) {
        const value = image.values[p * image.c + (image.c === 1 ? 0 : k)];
        out[p * 4 + k] = Math.round(255 * displayValue(value, kind, gain, valueRange, exposure));
      }
      out[p * 4 + 3] = 255;
    }
    return out;
  }

  // RGBA bytes of a scalar map through a 256-entry colour table (flat [r, g, b, ...]), from 0
  // to `top`; pixels where `mask` is 0 are grey.
  function colourMapRGBA(map, mask, top, table) {
    const out = new Uint8ClampedArray(map.w * map.h * 4);
    for (let p = 0; p < map.w * map.h; p++) {
      const inside = !mask || mask.values[p] > 0;
      const t = Math.min(Math.max(map.values[p * map.c] / top, 0), 1);
      const i = Math.round(t * 255);
      for (let k = 0; k < 3; k++) out[p * 4 + k] = inside ? table[i * 3 + k] : 96;
      out[p * 4 + 3] = 255;
    }
    return out;
  }

  root.reportPixels = { decodeHalf, srgbEncode, tonemap, displayValue, displayRGBA,
                        colourMapRGBA };
})(typeof globalThis !== "undefined" ? globalThis : window);

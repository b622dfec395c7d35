/* The registry of a page's data: each data/<key>.js file calls reportData.add(key, record)
 * with a deflated, base64-encoded array (h, w, c, type f16 or u8; see image_data.py), or
 * reportData.addJSON(key, value) with render settings. `get(key)` inflates an array once
 * (DecompressionStream, no network) and resolves to {w, h, c, values}.
 * Example: reportData.get("reference-abc/final").then((image) => image.values[0]). */
(function (root) {
  "use strict";
  const records = {};
  const settings = {};
  const decoded = {};

  async function inflate(base64) {
    const bytes = Uint8Array.from(atob(base64), (ch) => ch.charCodeAt(0));
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }

  async function decode(record) {
    const bytes = await inflate(record.data);
    const values = record.type === "f16"
      ? root.reportPixels.decodeHalf(new Uint16Array(bytes.buffer, bytes.byteOffset,
                                                     bytes.byteLength / 2))
      : bytes;
    return { w: record.w, h: record.h, c: record.c, values };
  }

  root.reportData = {
    add(key, record) { records[key] = record; },
    addJSON(key, value) { settings[key] = value; },
    has(key) { return key in records || key in settings; },
    settings(key) { return settings[key]; },
    get(key) {
      if (!(key in records)) return Promise.reject(new Error(`no data ${key}`));
      if (!(key in decoded)) decoded[key] = decode(records[key]);
      return decoded[key];
    },
  };
})(window);

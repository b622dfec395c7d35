/* The error views of one pair (a real-time entry against the reference): its abs, rel and flip
 * maps (those the manifest has) and the reference's own noise (sigma, in the units of abs, so it
 * shares abs's colour bar: an abs error near sigma is within the reference's noise). Each map
 * goes through magma from 0 to the top of its colour bar (`ranges`, shared by every pair of the
 * page so that flipping between pairs keeps one scale), with the pixels outside the pair's mask
 * grey. Beside each: the colour bar, the map's name and its statistic under the mask; beside
 * them all, the pair's score cells.
 * Example: reportErrors.build(section, manifest); reportErrors.draw(manifest, 0, "linear"). */
(function (root) {
  "use strict";
  const ORDER = ["abs", "rel", "flip", "sigma"];
  const DECADES = 3;  // a log colour bar spans top / 10^3 .. top

  function element(tag, attributes = {}, text = "") {
    const node = document.createElement(tag);
    for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
    if (text) node.textContent = text;
    return node;
  }

  // A number as the page prints it: three significant digits, "n/a" where there is none.
  function format(value) {
    if (value === null || value === undefined || !Number.isFinite(value)) return "n/a";
    return String(Number(value.toPrecision(3)));
  }

  // The maps a page shows: every map of its entries, and sigma where the reference has noise.
  function mapNames(manifest) {
    const names = new Set();
    for (const image of manifest.images) Object.keys(image.maps || {}).forEach((n) => names.add(n));
    if (manifest.images[manifest.images.length - 1].sigma) names.add("sigma");
    return ORDER.filter((name) => names.has(name));
  }

  function top(manifest, name) {
    return manifest.ranges[name === "sigma" ? "abs" : name];
  }

  // The colour bar: magma left (0, or top / 10^DECADES on a log scale) to right (top).
  function drawBar(canvas, table) {
    canvas.width = 256;
    canvas.height = 1;
    const rgba = new Uint8ClampedArray(256 * 4);
    for (let i = 0; i < 256; i++) {
      for (let k = 0; k < 3; k++) rgba[i * 4 + k] = table[i * 3 + k];
      rgba[i * 4 + 3] = 255;
    }
    canvas.getContext("2d").putImageData(new ImageData(rgba, 256, 1), 0, 0);
  }

  const figures = {};  // map name -> {canvas, low, high, statistic}

  function build(section, manifest) {
    section.replaceChildren();
    for (const name of mapNames(manifest)) {
      const figure = element("figure", { class: "view error-view", "data-figure": name });
      const viewport = element("div", { class: "viewport" });
      const canvas = element("canvas", { "data-map": name });
      viewport.append(canvas);
      const caption = element("figcaption");
      const label = element("div", { class: "map-label" }, manifest.map_labels[name] || name);
      const bar = element("div", { class: "colour-bar" });
      const gradient = element("canvas", { "aria-hidden": "true" });
      drawBar(gradient, root.reportColormaps.magma);
      const low = element("span", { class: "bar-low" }, "0");
      const high = element("span", { class: "bar-high" }, format(top(manifest, name)));
      bar.append(low, gradient, high);
      const statistic = element("div", { class: "statistic" });
      caption.append(label, bar, statistic);
      figure.append(viewport, caption);
      section.append(figure);
      root.reportViews.add(canvas, name);
      figures[name] = { canvas, low, high, statistic };
    }
  }

  // A map's values placed on a linear scale of [0, top]: as they are, or their logarithm, with
  // top / 10^DECADES at 0 (and everything below it there).
  function onScale(map, mapTop, scale) {
    if (scale !== "log") return map;
    const values = new Float32Array(map.values.length);
    for (let i = 0; i < values.length; i++) {
      const ratio = Math.max(map.values[i], 0) / mapTop;
      values[i] = ratio > 0 ? mapTop * Math.min(Math.max(1 + Math.log10(ratio) / DECADES, 0), 1)
        : 0;
    }
    return { w: map.w, h: map.h, c: map.c, values };
  }

  // The mean of a map under the mask (all pixels where there is none).
  function maskedMean(map, mask) {
    let sum = 0;
    let count = 0;
    for (let p = 0; p < map.w * map.h; p++) {
      if (mask && !(mask.values[p] > 0)) continue;
      sum += map.values[p * map.c];
      count += 1;
    }
    return count ? sum / count : null;
  }

  function drawScores(section, entry) {
    const table = element("table", { class: "numbers pair-scores" });
    table.append(element("caption", {}, `${entry.label} against the reference`));
    const head = element("tr");
    ["metric", "score", "noise floor"].forEach((text) => head.append(element("th", {}, text)));
    table.append(head);
    for (const cell of entry.scores || []) {
      const row = element("tr", { "data-metric": cell.metric });
      row.append(element("th", { scope: "row" }, cell.label), element("td", {}, cell.text),
                 element("td", {}, cell.floor));
      table.append(row);
    }
    section.replaceChildren(table);
  }

  // Draws every error view of the pair of entry `pairIndex`; `scale` is "linear" or "log".
  async function draw(manifest, pairIndex, scale) {
    const entry = manifest.images[pairIndex];
    const reference = manifest.images[manifest.images.length - 1];
    const mask = entry.mask ? await root.reportData.get(entry.mask) : null;
    const keys = { ...entry.maps, ...(reference.sigma ? { sigma: reference.sigma } : {}) };
    await Promise.all(Object.entries(figures).map(async ([name, figure]) => {
      const map = await root.reportData.get(keys[name]);
      const mapTop = top(manifest, name);
      const rgba = root.reportPixels.colourMapRGBA(onScale(map, mapTop, scale), mask, mapTop,
                                                   root.reportColormaps.magma);
      root.reportViews.draw(figure.canvas, rgba, map.w, map.h);
      figure.low.textContent = scale === "log" ? format(mapTop / 10 ** DECADES) : "0";
      const statistic = name === "sigma"
        ? { name: "mean", value: maskedMean(map, mask) } : entry.statistics[name];
      figure.statistic.textContent = statistic ? `${statistic.name}: ${format(statistic.value)}`
        : "";
    }));
    const title = document.getElementById("pair-title");
    if (title) title.textContent = `Error of ${entry.label} against the reference`;
    const scores = document.getElementById("pair-scores");
    if (scores) drawScores(scores, entry);
  }

  root.reportErrors = { build, draw, format, mapNames };
})(window);

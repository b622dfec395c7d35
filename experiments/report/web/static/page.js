/* A comparison page: the images of every real-time entry and the reference, flipped in one main
 * view (buttons, keys 1..N), a wipe between any two, the error maps of the pair the shown entry
 * forms with the reference, the exposure of HDR data in stops (EV), the render settings of each
 * image and every entry's scores. Everything comes from the #manifest JSON and the data scripts
 * the page loaded (reportData); nothing is fetched.
 * Test API, window.report: ready (a Promise of the first complete draw), current, show(i),
 * exposure, setExposure(ev), pair, transforms(), fit(); document.body.dataset carries ready,
 * image (the shown index) and drawn (a count of main-view draws). */
(function () {
  "use strict";
  const manifest = JSON.parse(document.getElementById("manifest").textContent);
  const images = manifest.images;
  const last = images.length - 1;  // the reference
  const EV_LIMIT = 8;
  const state = { current: 0, pair: 0, exposure: 0, drawn: 0, scale: "linear" };
  const $ = (selector) => document.querySelector(selector);
  const canvases = { main: $('canvas[data-view="main"]'), first: $('canvas[data-view="wipe-first"]'),
                     second: $('canvas[data-view="wipe-second"]') };
  const wipe = { first: $("#wipe-first"), second: $("#wipe-second") };

  // Draws run one after another, so a key held down never interleaves two draws of a canvas.
  let queue = Promise.resolve();
  function serially(task) {
    const run = queue.then(task);
    queue = run.catch(() => {});
    return run;
  }

  function name(i) {
    return `${i + 1} ${images[i].label}`;
  }

  async function drawImage(canvas, i) {
    const image = await reportData.get(images[i].data);
    const rgba = reportPixels.displayRGBA(image, manifest.kind, state.exposure,
                                          manifest.value_range, manifest.exposure);
    reportViews.draw(canvas, rgba, image.w, image.h);
  }

  async function drawMain() {
    await drawImage(canvases.main, state.current);
    const shown = images[state.current];
    $("#main-caption").textContent = `${name(state.current)}`
      + (shown.reference ? " (reference)" : " (real-time)");
    document.querySelectorAll("#toolbar button.image").forEach((button) => {
      button.setAttribute("aria-pressed", String(Number(button.dataset.index) === state.current));
    });
    document.querySelectorAll("#metric-table tr[data-index]").forEach((row) => {
      row.classList.toggle("shown", Number(row.dataset.index) === state.current);
    });
    document.body.dataset.image = String(state.current);
    state.drawn += 1;
    document.body.dataset.drawn = String(state.drawn);
  }

  function drawWipe() {
    return Promise.all([drawImage(canvases.first, Number(wipe.first.value)),
                        drawImage(canvases.second, Number(wipe.second.value))]);
  }

  function drawErrors() {
    return reportErrors.draw(manifest, state.pair, state.scale);
  }

  // Shows image i in the main view; an entry also becomes the pair of the error maps, while the
  // reference keeps the pair of the entry shown before it.
  function show(i) {
    return serially(async () => {
      if (!(i >= 0 && i <= last)) return;
      state.current = i;
      const newPair = !images[i].reference && i !== state.pair;
      if (!images[i].reference) state.pair = i;
      await drawMain();
      if (newPair) await drawErrors();
    });
  }

  function setExposure(ev) {
    return serially(async () => {
      const value = Math.min(Math.max(Number(ev) || 0, -EV_LIMIT), EV_LIMIT);
      state.exposure = Math.round(value * 100) / 100;
      $("#exposure").value = String(state.exposure);
      $("#exposure-value").textContent = `${state.exposure >= 0 ? "+" : "\u2212"}`
        + `${Math.abs(state.exposure).toFixed(1)} EV`;
      await Promise.all([drawMain(), drawWipe()]);
    });
  }

  function fit() {
    reportViews.fit();
  }

  function openSettings(i) {
    const settings = reportData.settings(images[i].settings);
    $("#settings-title").textContent = `render settings: ${images[i].label}`;
    $("#settings-text").textContent = settings === undefined ? "no settings recorded"
      : JSON.stringify(settings, null, 2);
    $("#settings").showModal();
  }

  function buildToolbar() {
    const toolbar = $("#toolbar");
    images.forEach((image, i) => {
      const group = document.createElement("span");
      group.className = "choice";
      const button = document.createElement("button");
      Object.assign(button, { type: "button", className: "image", textContent: name(i),
                              title: `show ${image.label} (key ${i + 1})` });
      button.dataset.index = String(i);
      button.setAttribute("aria-pressed", String(i === state.current));
      button.addEventListener("click", () => show(i));
      const settings = document.createElement("button");
      Object.assign(settings, { type: "button", className: "settings", textContent: "settings",
                                title: `render settings of ${image.label}` });
      settings.dataset.index = String(i);
      settings.addEventListener("click", () => openSettings(i));
      group.append(button, settings);
      toolbar.append(group);
    });
  }

  function buildWipe() {
    for (const [side, chosen] of [["first", 0], ["second", last]]) {
      images.forEach((image, i) => wipe[side].append(new Option(name(i), String(i), false,
                                                                 i === chosen)));
      wipe[side].addEventListener("change", () => serially(drawWipe));
    }
  }

  function buildScale() {
    const select = $("#error-scale");
    if (!select) return;
    select.append(new Option("linear", "linear", true, true), new Option("log (3 decades)", "log"));
    select.addEventListener("change", () => serially(() => {
      state.scale = select.value;
      return drawErrors();
    }));
  }

  function tableRow(header, cells, cellTag = "td") {
    const tr = document.createElement("tr");
    const th = document.createElement("th");
    th.scope = cellTag === "th" ? "col" : "row";
    th.textContent = header;
    tr.append(th);
    for (const text of cells) {
      const cell = document.createElement(cellTag);
      if (cellTag === "th") cell.scope = "col";
      cell.textContent = text;
      tr.append(cell);
    }
    return tr;
  }

  // Rows: every entry, then the noise floor (the reference against itself across seeds: the
  // score a perfect real-time renderer would get); columns: every metric.
  function buildMetricTable() {
    const entries = images.map((image, i) => ({ image, i })).filter((e) => !e.image.reference);
    const metrics = new Map();  // metric -> its column title
    for (const { image } of entries) {
      for (const cell of image.scores || []) {
        if (!metrics.has(cell.metric)) metrics.set(cell.metric, cell.label);
      }
    }
    const cellOf = (image, metric) => (image.scores || []).find((c) => c.metric === metric);
    const head = document.createElement("thead");
    head.append(tableRow("image", [...metrics.values()], "th"));
    const body = document.createElement("tbody");
    for (const { image, i } of entries) {
      const tr = tableRow(name(i), [...metrics.keys()].map((m) => cellOf(image, m)?.text ?? ""));
      tr.dataset.index = String(i);
      body.append(tr);
    }
    const floors = [...metrics.keys()].map((m) => {
      const found = entries.map(({ image }) => cellOf(image, m)?.floor).filter(Boolean);
      return [...new Set(found)].join(" / ");  // one floor per metric, unless entries differ
    });
    const floorRow = tableRow("noise floor", floors);
    floorRow.className = "floor";
    body.append(floorRow);
    $("#metric-table").replaceChildren(head, body);
  }

  // The image a link asks for: "#image=<label>" (the index links each score to its image).
  function linkedImage() {
    const found = /^#image=(.*)$/.exec(window.location.hash);
    if (!found) return null;
    let label;
    try {
      label = decodeURIComponent(found[1]);
    } catch (error) {
      return null;  // a malformed link shows the first image
    }
    const i = images.findIndex((image) => image.label === label || image.variant === label);
    return i >= 0 ? i : null;
  }

  function onKey(event) {
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    const target = event.target;
    if (target instanceof HTMLSelectElement || target instanceof HTMLTextAreaElement
        || (target instanceof HTMLInputElement && target.type !== "range")) return;
    if (/^[1-9]$/.test(event.key) && Number(event.key) <= images.length) {
      show(Number(event.key) - 1);
    } else if (event.key === "e") {
      setExposure(state.exposure + 0.5);
    } else if (event.key === "E") {
      setExposure(state.exposure - 0.5);
    } else if (event.key === "f") {
      fit();
    } else {
      return;
    }
    event.preventDefault();
  }

  function start() {
    const linked = linkedImage();
    if (linked !== null) {
      state.current = linked;
      if (!images[linked].reference) state.pair = linked;
    }
    reportViews.setImageSize(manifest.width, manifest.height);
    buildToolbar();
    buildWipe();
    buildScale();
    buildMetricTable();
    reportViews.add(canvases.main, "main");
    reportViews.add(canvases.first, "wipe-first");
    reportViews.add(canvases.second, "wipe-second");
    reportErrors.build($("#errors"), manifest);
    $("#exposure").addEventListener("input", (event) => setExposure(event.target.value));
    $("#exposure-reset").addEventListener("click", () => setExposure(0));
    $("#fit").addEventListener("click", fit);
    document.addEventListener("keydown", onKey);
    window.addEventListener("hashchange", () => {
      const i = linkedImage();
      if (i !== null) show(i);
    });
    return serially(() => Promise.all([drawMain(), drawWipe(), drawErrors()])).then(() => {
      document.body.dataset.ready = "true";
    });
  }

  window.report = {
    ready: start(),
    get current() { return state.current; },
    get exposure() { return state.exposure; },
    get pair() { return state.pair; },
    show,
    setExposure,
    fit,
    transforms: () => reportViews.transforms(),
  };
})();

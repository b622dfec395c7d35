/* The image views of a comparison page: one <canvas> per view at the image's own pixel size,
 * every one shown at the same CSS size (scaled up with `image-rendering: pixelated`, so each
 * image pixel stays a sharp square) and wrapped by Panzoom. The views show the same scene
 * through the same camera, so they keep one transform: a wheel zoom or a drag in any view
 * applies the same scale and pan to every other, and fit resets them all. Panzoom's pan is in
 * the element's own CSS pixels, which is why every view shares one CSS size.
 * Example: reportViews.add(canvas, "main"); reportViews.draw(canvas, rgba, w, h). */
(function (root) {
  "use strict";
  const MAX_SIZE = 560;     // CSS pixels of the longer side, so two views fit side by side
  const ZOOM = { minScale: 0.25, maxScale: 64, step: 0.6, cursor: "grab" };
  const views = [];         // {name, canvas, panzoom}
  let following = false;    // true while one view's transform is copied onto the others

  // The CSS size of every view: a whole multiple of the image where it is small (pixels stay
  // equal squares), else the image shrunk to fit MAX_SIZE.
  function displaySize(width, height) {
    const fit = MAX_SIZE / Math.max(width, height);
    const factor = fit >= 1 ? Math.floor(fit) : fit;
    return { width: width * factor, height: height * factor };
  }

  function setImageSize(width, height) {
    const size = displaySize(width, height);
    const style = document.documentElement.style;
    style.setProperty("--view-width", `${size.width}px`);
    style.setProperty("--view-height", `${size.height}px`);
    return size;
  }

  // Copies the transform of `source` onto every other view, silently (no events), so that a
  // copy does not itself start another round of copies.
  function follow(source) {
    if (following) return;
    following = true;
    try {
      const scale = source.panzoom.getScale();
      const { x, y } = source.panzoom.getPan();
      for (const view of views) {
        if (view === source) continue;
        view.panzoom.zoom(scale, { animate: false, silent: true, force: true });
        view.panzoom.pan(x, y, { animate: false, silent: true, force: true });
      }
    } finally {
      following = false;
    }
  }

  function add(canvas, name) {
    const view = { name, canvas, panzoom: root.Panzoom(canvas, ZOOM) };
    views.push(view);
    canvas.addEventListener("panzoomchange", () => follow(view));
    canvas.parentElement.addEventListener("wheel", (event) => view.panzoom.zoomWithWheel(event),
                                          { passive: false });
    if (views.length > 1) {  // a view added later takes the transform the others have now
      const first = views[0].panzoom;
      view.panzoom.zoom(first.getScale(), { animate: false, silent: true, force: true });
      view.panzoom.pan(first.getPan().x, first.getPan().y,
                       { animate: false, silent: true, force: true });
    }
    return view;
  }

  // Puts RGBA bytes of an image of width x height pixels on `canvas`, one canvas pixel each.
  function draw(canvas, rgba, width, height) {
    if (canvas.width !== width) canvas.width = width;
    if (canvas.height !== height) canvas.height = height;
    canvas.getContext("2d").putImageData(new ImageData(rgba, width, height), 0, 0);
  }

  function fit() {
    for (const view of views) view.panzoom.reset({ animate: false, silent: true });
  }

  function transforms() {
    return views.map((view) => ({ view: view.name, scale: view.panzoom.getScale(),
                                  x: view.panzoom.getPan().x, y: view.panzoom.getPan().y }));
  }

  root.reportViews = { displaySize, setImageSize, add, draw, fit, transforms };
})(window);

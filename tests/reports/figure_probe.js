// Appended to a copy of a report by tests/reports/figure_probe.hpp and run in headless Chromium:
// measures every figure as the browser drew it and writes one JSON line per figure into
// <pre id="figure-probe">, which --dump-dom returns. The report itself has no scripts.
//
// Per figure:
//   id, caption            the <figure> id and its caption text
//   ink                    share of the pixels inside the plot area (the rect marked
//                          class="plot-area"; white and the grid greys are background)
//                          that are not background that are not background
//   dominant               share of plot-area pixels taken by the most common non-background colour
//   colours                non-background colours each on more than 0.2 % of the plot area
//   red_lines, dashed, stars, hollow_circles, bands   marks the caption may name
//   overlaps               pairs of text boxes that intersect (rendered DOM boxes), and value
//                          labels that intersect a bar
(function () {
  const out = document.createElement('pre');
  out.id = 'figure-probe';
  document.body.appendChild(out);
  const lines = [];
  const background = (r, g, b) =>
    (r > 244 && g > 244 && b > 244) ||                    // white, #f2f2f2 minor grid
    (Math.abs(r - g) < 6 && Math.abs(g - b) < 6 && r > 215);  // the major grid grey
  const isRed = (c) => {
    const m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(c || '');
    if (!m) return false;
    const r = parseInt(m[1], 16), g = parseInt(m[2], 16), b = parseInt(m[3], 16);
    return r > 200 && g < 80 && b < 80;  // #ff3b30, not the palette's vermillion #d55e00
  };
  const intersect = (a, b, slack) =>
    a.left + slack < b.right && b.left + slack < a.right && a.top + slack < b.bottom && b.top + slack < a.bottom;

  function marks(svg) {
    const m = { red_lines: 0, dashed: 0, stars: 0, hollow_circles: 0, bands: 0 };
    for (const p of svg.querySelectorAll('.data path, .data line')) {
      if (isRed(p.getAttribute('stroke'))) ++m.red_lines;
      if (p.getAttribute('stroke-dasharray')) ++m.dashed;
      const op = parseFloat(p.getAttribute('fill-opacity') || '1');
      if (p.getAttribute('stroke') === 'none' && op < 0.5) ++m.bands;
    }
    for (const p of svg.querySelectorAll('path[stroke-dasharray]')) if (!p.closest('.data')) ++m.dashed;
    for (const p of svg.querySelectorAll('.scatter path, .data path')) {
      if ((p.getAttribute('d') || '').split('L').length >= 10 && p.getAttribute('stroke') === '#000000') ++m.stars;
    }
    for (const c of svg.querySelectorAll('.scatter circle, .data circle')) {
      if (c.getAttribute('fill') === 'none' || c.getAttribute('fill') === '#ffffff') ++m.hollow_circles;
    }
    return m;
  }

  function overlaps(svg) {
    const texts = [...svg.querySelectorAll('text')].filter((t) => t.textContent.trim() !== '');
    const boxes = texts.map((t) => t.getBoundingClientRect());
    const found = [];
    for (let i = 0; i < texts.length; ++i) {
      for (let j = i + 1; j < texts.length; ++j) {
        if (intersect(boxes[i], boxes[j], 0.5)) found.push(texts[i].textContent + ' | ' + texts[j].textContent);
      }
    }
    for (const bar of svg.querySelectorAll('.bars rect')) {
      const rb = bar.getBoundingClientRect();
      for (let i = 0; i < texts.length; ++i) {
        if (texts[i].closest('.bars') && intersect(boxes[i], rb, 0.5)) found.push(texts[i].textContent + ' | bar');
      }
    }
    // Reference lines of bar charts (dashed, outside the clipped data layer) struck through a
    // label: a vertical line inside a text box's width and height.
    for (const line of svg.querySelectorAll('path[stroke-dasharray]')) {
      if (line.closest('.data') || line.closest('.legend')) continue;
      const rl = line.getBoundingClientRect();
      if (rl.width > 1) continue;
      for (let i = 0; i < texts.length; ++i) {
        const b = boxes[i];
        if (rl.left > b.left + 0.5 && rl.left < b.right - 0.5 && rl.top < b.bottom - 0.5 && rl.bottom > b.top + 0.5)
          found.push(texts[i].textContent + ' | reference line');
      }
    }
    return found;
  }

  function pixels(svg, area) {
    return new Promise((resolve) => {
      const w = svg.width.baseVal.value, h = svg.height.baseVal.value;
      const img = new Image();
      img.onload = () => {
        const canvas = document.createElement('canvas');
        canvas.width = w;
        canvas.height = h;
        const ctx = canvas.getContext('2d');
        ctx.drawImage(img, 0, 0, w, h);
        // Inside the frame by 2 px, so that the frame's stroke is not counted.
        const x0 = Math.ceil(area.x + 2), y0 = Math.ceil(area.y + 2);
        const x1 = Math.floor(area.x + area.width - 2), y1 = Math.floor(area.y + area.height - 2);
        const data = ctx.getImageData(x0, y0, x1 - x0, y1 - y0).data;
        const counts = new Map();
        let ink = 0;
        for (let k = 0; k < data.length; k += 4) {
          const r = data[k], g = data[k + 1], b = data[k + 2];
          if (background(r, g, b)) continue;
          ++ink;
          const key = (r >> 3) + ',' + (g >> 3) + ',' + (b >> 3);  // colours within 8 levels alike
          counts.set(key, (counts.get(key) || 0) + 1);
        }
        const total = data.length / 4;
        let dominant = 0;
        for (const v of counts.values()) dominant = Math.max(dominant, v);
        let colours = 0;
        for (const v of counts.values()) if (v > 0.002 * total) ++colours;
        resolve({ ink: ink / total, dominant: dominant / total, colours });
      };
      img.onerror = () => resolve({ error: 'image did not load' });
      img.src = 'data:image/svg+xml;charset=utf-8,' + encodeURIComponent(new XMLSerializer().serializeToString(svg));
    });
  }

  const jobs = [];
  for (const fig of document.querySelectorAll('figure')) {
    const svg = fig.querySelector('svg');
    if (!svg) continue;
    const cap = fig.querySelector('figcaption');
    const area = svg.querySelector('rect.plot-area');
    const r = { id: fig.id, title: (svg.querySelector('title') || {}).textContent || '',
                caption: cap ? cap.textContent : '', overlaps: overlaps(svg), ...marks(svg) };
    if (!area) {
      r.error = 'no rect.plot-area';
      jobs.push(Promise.resolve(r));
      continue;
    }
    const a = { x: area.x.baseVal.value, y: area.y.baseVal.value, width: area.width.baseVal.value,
                height: area.height.baseVal.value };
    jobs.push(pixels(svg, a).then((p) => Object.assign(r, p)));
  }
  Promise.all(jobs).then((rs) => {
    for (const r of rs) lines.push(JSON.stringify(r));
    out.textContent = lines.join('\n') + '\nEND\n';
  });
})();

// Injected at the start of report.html's <head> by tsp_report_page_test:
// records every script error, and after load writes what the test checks
// into a pre element (id tsp-check) as JSON, for chromium --dump-dom to carry out.
(function () {
  const errors = [];
  window.addEventListener('error', e => errors.push('error: ' + e.message));
  window.addEventListener('unhandledrejection', e => errors.push('rejection: ' + e.reason));
  const consoleError = console.error;
  console.error = function (...args) {
    errors.push('console.error: ' + args.join(' '));
    consoleError.apply(console, args);
  };
  // The page draws its charts one a task after it has shown; check once
  // they are all there (body[data-charts-drawn]), or at once without charts.
  const drawn = () => !document.querySelector('figure.chart') || document.body.dataset.chartsDrawn;
  const whenDrawn = f => (drawn() ? setTimeout(f, 0) : setTimeout(() => whenDrawn(f), 20));
  window.addEventListener('load', () => whenDrawn(() => {
    const r = {
      errors: errors,
      innerWidth: window.innerWidth,
      scrollWidth: document.documentElement.scrollWidth,
      charts: [], cards: [], overflowing: [], images: document.images.length,
    };
    for (const fig of document.querySelectorAll('figure.chart')) {
      const c = fig.querySelector('canvas');
      const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let drawn = 0, coloured = 0;
      for (let i = 0; i < px.length; i += 4) {
        if (px[i + 3] === 0) continue;
        ++drawn;
        const hi = Math.max(px[i], px[i + 1], px[i + 2]), lo = Math.min(px[i], px[i + 1], px[i + 2]);
        if (px[i + 3] > 128 && hi - lo > 60) ++coloured;  // a series' colour, not grid or text
      }
      r.charts.push({id: fig.dataset.chart, width: c.clientWidth, height: c.clientHeight,
                     right: c.getBoundingClientRect().right, drawn: drawn, coloured: coloured});
    }
    // Drag across the middle of the first chart: the x range narrows; a
    // double-click brings it back.
    const first = document.querySelector('figure.chart canvas');
    if (first && window.Chart) {
      const chart = Chart.getChart(first), x = chart.scales.x;
      const before = [x.min, x.max], box = first.getBoundingClientRect();
      const at = (type, fx, fy) => new MouseEvent(type, {
        bubbles: true, button: 0, clientX: box.left + fx * box.width,
        clientY: box.top + fy * box.height});
      first.dispatchEvent(at('mousedown', 0.4, 0.3));
      window.dispatchEvent(at('mousemove', 0.6, 0.6));
      window.dispatchEvent(at('mouseup', 0.6, 0.6));
      const zoomed = [chart.scales.x.min, chart.scales.x.max];
      first.dispatchEvent(new MouseEvent('dblclick', {bubbles: true}));
      r.zoom = {before: before, zoomed: zoomed, reset: [chart.scales.x.min, chart.scales.x.max]};
    }
    for (const card of document.querySelectorAll('.card')) {
      const verdict = card.querySelector('.ok, .bad');
      r.cards.push({
        run: card.dataset.run, best: card.classList.contains('best'),
        verdict: verdict ? verdict.textContent : '',
        numbers: Array.from(card.querySelectorAll('[data-col]'),
                            n => ({col: n.dataset.col, text: n.textContent})),
      });
    }
    for (const e of document.querySelectorAll('body *'))
      if (e.getBoundingClientRect().right > window.innerWidth + 0.5)
        r.overflowing.push(e.tagName + (e.id ? '#' + e.id : '') + (e.className ? '.' + e.className : ''));
    const out = document.createElement('pre');
    out.id = 'tsp-check';
    out.textContent = JSON.stringify(r);
    document.body.appendChild(out);
  }));
})();

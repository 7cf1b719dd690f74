// The charts of a run report (app/report/html_report.h): reads the page's JSON data block and
// draws one Chart.js 3 line chart per entry of data.charts. Every chart shares one time range:
// the wheel zooms it around the cursor, shift-drag zooms to a box, a drag pans, a double-click
// or the "reset zoom" button shows the whole run. Ticks in contact are shaded on every chart.
// window.teleopReport (set before Chart.js) counts the charts and those drawn.
(function () {
  'use strict';
  const report = window.teleopReport;
  const data = JSON.parse(document.getElementById('teleop-data').textContent);
  const full = { min: data.t[0], max: data.t[1] > data.t[0] ? data.t[1] : data.t[0] + 1e-3 };
  const view = { min: full.min, max: full.max };
  const charts = [];

  // the points of one series as Chart.js reads them unparsed: {x, y}, null y for a gap
  function points(key) {
    const s = data.series[key];
    const out = new Array(s.t.length);
    for (let i = 0; i < s.t.length; ++i) out[i] = { x: s.t[i], y: s.v[i] };
    return out;
  }

  // the hovered time's nearest point of every dataset (Chart.js's own modes want one x for all)
  Chart.Interaction.modes.teleopNearestX = function (chart, e) {
    const items = [];
    const x = chart.scales.x.getValueForPixel(e.x);
    chart.data.datasets.forEach(function (ds, di) {
      if (!chart.isDatasetVisible(di) || ds.teleopLimit) return;
      const pts = ds.data;
      let lo = 0, hi = pts.length - 1;
      if (hi < 0) return;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (pts[mid].x < x) lo = mid; else hi = mid;
      }
      const i = Math.abs(pts[lo].x - x) <= Math.abs(pts[hi].x - x) ? lo : hi;
      if (pts[i].y === null) return;
      const element = chart.getDatasetMeta(di).data[i];
      if (element) items.push({ element: element, datasetIndex: di, index: i });
    });
    return items;
  };

  // contact shading under the lines, and the first draw counted
  const teleopPlugin = {
    id: 'teleop',
    beforeDatasetsDraw: function (chart) {
      const area = chart.chartArea, x = chart.scales.x, ctx = chart.ctx;
      ctx.save();
      ctx.fillStyle = 'rgba(253, 208, 162, 0.55)';
      for (const [b, e] of data.contact) {
        const left = Math.max(area.left, x.getPixelForValue(b));
        const right = Math.min(area.right, x.getPixelForValue(e));
        if (right >= left) ctx.fillRect(left, area.top, Math.max(1, right - left), area.bottom - area.top);
      }
      ctx.restore();
    },
    afterRender: function (chart) {
      if (!chart.$teleopRendered) {
        chart.$teleopRendered = true;
        report.rendered += 1;
        // milliseconds since navigation start when the last chart first drew
        if (report.rendered === report.charts) report.renderedAt = performance.now();
      }
    },
  };

  function datasets(spec) {
    return spec.lines.map(function (line) {
      const limit = line.series === undefined;
      return {
        label: line.label,
        data: limit ? [{ x: full.min, y: line.value }, { x: full.max, y: line.value }] : points(line.series),
        borderColor: line.color,
        backgroundColor: line.color,
        borderWidth: limit ? 1 : 1.3,
        borderDash: line.dashed ? [6, 4] : undefined,
        pointRadius: 0,
        pointHoverRadius: limit ? 0 : 3,
        spanGaps: false,
        teleopLimit: limit,
      };
    });
  }

  let pending = false;
  function applyView() {
    if (pending) return;
    pending = true;
    window.requestAnimationFrame(function () {
      pending = false;
      for (const c of charts) {
        c.options.scales.x.min = view.min;
        c.options.scales.x.max = view.max;
        c.update('none');
      }
    });
  }
  function setView(min, max) {
    const span = Math.max(max - min, (full.max - full.min) * 1e-6);
    min = Math.max(full.min, Math.min(min, full.max - span));
    view.min = min;
    view.max = Math.min(full.max, min + span);
    applyView();
  }
  function reset() { setView(full.min, full.max); }

  function interact(chart, canvas, box) {
    let drag = null;
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      const x = chart.scales.x.getValueForPixel(e.offsetX);
      const f = Math.exp(Math.max(-1, Math.min(1, e.deltaY * 0.002)));
      setView(x - (x - view.min) * f, x + (view.max - x) * f);
    }, { passive: false });
    canvas.addEventListener('mousedown', function (e) {
      drag = { x0: e.offsetX, min: view.min, max: view.max, box: e.shiftKey };
      if (drag.box) { box.style.display = 'block'; box.style.left = e.offsetX + 'px'; box.style.width = '0px'; }
      else canvas.style.cursor = 'grabbing';
    });
    window.addEventListener('mousemove', function (e) {
      if (!drag) return;
      const rect = canvas.getBoundingClientRect();
      const px = e.clientX - rect.left;
      if (drag.box) {
        box.style.left = Math.min(px, drag.x0) + 'px';
        box.style.width = Math.abs(px - drag.x0) + 'px';
      } else {
        const scale = chart.scales.x;
        const dt = (px - drag.x0) * (drag.max - drag.min) / Math.max(1, scale.right - scale.left);
        setView(drag.min - dt, drag.max - dt);
      }
    });
    window.addEventListener('mouseup', function (e) {
      if (!drag) return;
      if (drag.box) {
        box.style.display = 'none';
        const rect = canvas.getBoundingClientRect();
        const px = e.clientX - rect.left;
        if (Math.abs(px - drag.x0) > 3) {
          const a = chart.scales.x.getValueForPixel(Math.min(px, drag.x0));
          const b = chart.scales.x.getValueForPixel(Math.max(px, drag.x0));
          setView(a, b);
        }
      }
      canvas.style.cursor = '';
      drag = null;
    });
    canvas.addEventListener('dblclick', reset);
  }

  // every chart's box first, so the page is laid out once, not once per chart
  const container = document.getElementById('charts');
  report.charts = data.charts.length;
  const boxes = data.charts.map(function (spec) {
    const div = document.createElement('div');
    div.className = spec.wide ? 'chart' : 'chart narrow';
    div.id = 'chart-' + spec.id;
    const canvas = document.createElement('canvas');
    const box = document.createElement('div');
    box.className = 'zoombox';
    box.style.display = 'none';
    div.appendChild(canvas);
    div.appendChild(box);
    return { div: div, canvas: canvas, box: box };
  });
  const fragment = document.createDocumentFragment();
  for (const b of boxes) fragment.appendChild(b.div);
  container.appendChild(fragment);
  data.charts.forEach(function (spec, i) {
    const canvas = boxes[i].canvas, box = boxes[i].box;
    try {
      const chart = new Chart(canvas, {
        type: 'line',
        data: { datasets: datasets(spec) },
        plugins: [teleopPlugin],
        options: {
          animation: false,
          parsing: false,
          normalized: true,
          responsive: true,
          maintainAspectRatio: false,
          interaction: { mode: 'teleopNearestX', intersect: false },
          scales: {
            x: { type: 'linear', min: view.min, max: view.max, title: { display: true, text: 't [s]' } },
            // 4 significant digits: Chart.js's own labels of a 1e-7 scale are "2.0000000E-7"
            y: { title: { display: true, text: spec.y }, ticks: { callback: function (v) { return String(Number(Number(v).toPrecision(4))); } } },
          },
          plugins: {
            title: { display: true, text: spec.title },
            legend: { labels: { boxWidth: 14 } },
            tooltip: {
              callbacks: {
                title: function (items) { return items.length ? 't = ' + items[0].parsed.x.toFixed(4) + ' s' : ''; },
                label: function (item) { return item.dataset.label + ': ' + Number(item.parsed.y).toPrecision(5); },
              },
            },
          },
        },
      });
      charts.push(chart);
      interact(chart, canvas, box);
    } catch (err) {
      report.errors.push(spec.id + ': ' + String(err && err.message || err));
    }
  });
  const button = document.getElementById('reset-zoom');
  if (button) button.addEventListener('click', reset);
})();

// The study report's results table (app/study/study_report.h): every run is in the page's JSON
// block; the table shows a page of them at a time. A click on a header sorts every run by that
// column (numbers as numbers, empty cells last whichever the direction; again to reverse; status
// sorts errors, failed, ok); the page comes failures first (errors, failed, then ok, each in run
// order). window.teleopReport.sortBy(column) does what a click does, .runLinks lists every run's
// report link.
(function () {
  'use strict';
  const report = window.teleopReport;
  const table = document.getElementById('results');
  const source = document.getElementById('study-data');
  if (!table || !source) return;
  const data = JSON.parse(source.textContent);
  const kPage = 200;
  const rank = { error: 0, failed: 1, ok: 2 };
  const status = data.status;
  const figureFrom = status + 2;
  // a row: [linked, cell...]; keep each run's place in the default order for ties
  const rows = data.rows.map(function (r, i) { return { linked: r[0] === 1, cells: r.slice(1), order: i }; });
  let view = rows.slice();
  let page = 0;
  let sorted = { column: -1, ascending: true };
  const body = table.tBodies[0];
  const headers = Array.from(table.tHead.rows[0].cells);
  const pager = document.getElementById('pager');

  function key(row, column) {
    const text = row.cells[column];
    if (column === status) return String(rank[text] !== undefined ? rank[text] : 3);
    return text;
  }
  function compare(a, b) {
    const x = Number(a), y = Number(b);
    if (!isNaN(x) && !isNaN(y)) return x - y;
    return a < b ? -1 : a > b ? 1 : 0;
  }
  function cell(text, cls) {
    const td = document.createElement('td');
    if (cls) td.className = cls;
    td.textContent = text;
    return td;
  }
  function render() {
    const pages = Math.max(1, Math.ceil(view.length / kPage));
    page = Math.min(page, pages - 1);
    const fragment = document.createDocumentFragment();
    for (const row of view.slice(page * kPage, (page + 1) * kPage)) {
      const tr = document.createElement('tr');
      tr.className = 'run-' + row.cells[status];
      row.cells.forEach(function (text, c) {
        if (c === 0 && row.linked) {
          const td = document.createElement('td');
          const a = document.createElement('a');
          a.href = 'runs/' + text + '/report.html';
          a.textContent = text;
          td.appendChild(a);
          tr.appendChild(td);
        } else {
          tr.appendChild(cell(text, c === 2 || c >= figureFrom ? 'num' : ''));
        }
      });
      fragment.appendChild(tr);
    }
    body.replaceChildren(fragment);
    headers.forEach(function (h, i) {
      h.classList.toggle('sorted-asc', i === sorted.column && sorted.ascending);
      h.classList.toggle('sorted-desc', i === sorted.column && !sorted.ascending);
    });
    pager.replaceChildren();
    if (pages > 1) {
      const button = function (label, to) {
        const b = document.createElement('button');
        b.type = 'button';
        b.textContent = label;
        b.disabled = to < 0 || to >= pages || to === page;
        b.addEventListener('click', function () { page = to; render(); });
        pager.appendChild(b);
      };
      button('« first', 0);
      button('‹ previous', page - 1);
      pager.appendChild(document.createTextNode(' runs ' + (page * kPage + 1) + '–' +
        Math.min(view.length, (page + 1) * kPage) + ' of ' + view.length + ' '));
      button('next ›', page + 1);
      button('last »', pages - 1);
    }
  }
  function sortBy(column) {
    const ascending = sorted.column === column ? !sorted.ascending : true;
    view = rows.slice();
    view.sort(function (ra, rb) {
      const a = key(ra, column), b = key(rb, column);
      if ((a === '') !== (b === '')) return a === '' ? 1 : -1;
      const c = compare(a, b);
      return (ascending ? c : -c) || ra.order - rb.order;
    });
    sorted = { column: column, ascending: ascending };
    page = 0;
    render();
  }
  headers.forEach(function (h, i) { h.addEventListener('click', function () { sortBy(i); }); });
  render();
  report.sortBy = sortBy;
  report.runLinks = rows.filter(function (r) { return r.linked; }).map(function (r) { return 'runs/' + r.cells[0] + '/report.html'; });
  report.runs = rows.length;
  report.table = true;
})();

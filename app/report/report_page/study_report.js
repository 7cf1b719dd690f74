// The study report's results table (app/study/study_report.h): a click on a header sorts the
// rows by that column (numbers as numbers, empty cells last; a second click reverses). The page
// comes with the failures first (errors, failed, then ok, each in run order).
(function () {
  'use strict';
  const table = document.getElementById('results');
  if (!table) return;
  const body = table.tBodies[0];
  const headers = Array.from(table.tHead.rows[0].cells);
  let sorted = { column: -1, ascending: true };
  function key(row, column) {
    const cell = row.cells[column];
    const text = cell.getAttribute('data-sort');
    return text !== null ? text : cell.textContent;
  }
  function compare(a, b) {
    const empty = (a === '') - (b === '');
    if (empty !== 0) return empty;
    const x = Number(a), y = Number(b);
    if (a !== '' && b !== '' && !isNaN(x) && !isNaN(y)) return x - y;
    return a < b ? -1 : a > b ? 1 : 0;
  }
  function sortBy(column) {
    const ascending = sorted.column === column ? !sorted.ascending : true;
    const rows = Array.from(body.rows);
    rows.sort(function (ra, rb) {
      const a = key(ra, column), b = key(rb, column);
      // empty cells stay last whichever the direction
      if ((a === '') !== (b === '')) return a === '' ? 1 : -1;
      const c = compare(a, b);
      return (ascending ? c : -c) || (Number(ra.dataset.order) - Number(rb.dataset.order));
    });
    for (const r of rows) body.appendChild(r);
    headers.forEach(function (h, i) {
      h.classList.toggle('sorted-asc', i === column && ascending);
      h.classList.toggle('sorted-desc', i === column && !ascending);
    });
    sorted = { column: column, ascending: ascending };
  }
  headers.forEach(function (h, i) { h.addEventListener('click', function () { sortBy(i); }); });
  window.teleopReport.sortBy = sortBy;
  window.teleopReport.table = true;
})();

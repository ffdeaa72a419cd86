// wivi's HTML report: draws the methods table, the trajectory map and the detail view of a
// test point from the page's data (the JSON of the #wivi-data script; its fields:
// tools/src/report/html/data.rs). Plain JavaScript, no library, no request.
'use strict';
(function () {
  const D = JSON.parse(document.getElementById('wivi-data').textContent);
  const NS = 'http://www.w3.org/2000/svg';
  const MAIN = ['wifi', 'visual', 'first_layer', 'double_layer'];
  const LABELS = {
    p_w: 'p_w: the WiFi network f_w',
    p_v: 'p_v: the vision network f_v',
    p_wv: 'p_wv: the joint network f_wv',
    p_wvm: 'p_w ⊙ p_v ⊙ p_wv, normalized',
    final: 'final: after the median (double layer)',
  };
  // Viridis (van der Walt and Smith, matplotlib 2015), nine stops.
  const VIRIDIS = ['#440154', '#472d7b', '#3b528b', '#2c728e', '#21918c', '#28ae80',
    '#5ec962', '#addc30', '#fde725'].map(function (c) {
    return [1, 3, 5].map(function (i) { return parseInt(c.substr(i, 2), 16); });
  });
  // Decades the log colour scale spans below the largest value.
  const DECADES = 4;
  const state = {
    day: D.main, method: 'double_layer', sortCol: null, sortDir: 1, point: null, log: true,
  };

  function h(tag, attrs, parent, text) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  function s(tag, attrs, parent) {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }

  function fmt(v, share) {
    if (v === null || v === undefined || !isFinite(v)) return '–';
    return share ? Math.round(100 * v) + '%' : v.toFixed(2);
  }

  // A position the data may leave null (a method without an estimate there).
  function ok(p) { return !!p && p[0] !== null && p[1] !== null && isFinite(p[0]) && isFinite(p[1]); }

  function xy(p) { return ok(p) ? '(' + p[0].toFixed(2) + ', ' + p[1].toFixed(2) + ') m' : '–'; }

  function day() { return D.days[state.day]; }

  function method() {
    const ms = day().methods;
    return ms.find(function (m) { return m.name === state.method; }) ||
      ms.find(function (m) { return m.name === 'double_layer'; }) || ms[0];
  }

  function onActivate(e, go) {
    e.addEventListener('click', go);
    e.addEventListener('keydown', function (ev) {
      if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); go(ev); }
    });
  }

  function renderDays() {
    const nav = document.getElementById('days');
    nav.textContent = '';
    D.days.forEach(function (d, i) {
      const label = 'day “' + d.name + '”' + (i === D.main ? ' (main)' : '');
      const b = h('button', { type: 'button', 'data-day': i, 'aria-pressed': i === state.day }, nav, label);
      b.addEventListener('click', function () { state.day = i; render(); });
    });
  }

  function renderSelect() {
    const sel = document.getElementById('method-select');
    sel.textContent = '';
    const current = method().name;
    day().methods.forEach(function (m) {
      const o = h('option', { value: m.name }, sel, m.name);
      if (m.name === current) o.selected = true;
    });
  }

  // Sorting puts values that are not numbers last, whichever the direction.
  function sortedMethods() {
    const ms = day().methods.slice();
    const c = state.sortCol;
    if (c === null) return ms;
    if (c < 0) return ms.sort(function (a, b) { return state.sortDir * a.name.localeCompare(b.name); });
    return ms.sort(function (a, b) {
      const x = a.figures[c], y = b.figures[c];
      const fx = x !== null && isFinite(x), fy = y !== null && isFinite(y);
      if (!fx || !fy) return fx === fy ? 0 : (fx ? -1 : 1);
      return state.sortDir * (x - y);
    });
  }

  function renderTable() {
    const d = day();
    document.getElementById('table-title').textContent =
      'Every method on day “' + d.name + '” (' + d.points.length + ' test points)';
    const t = document.getElementById('methods');
    t.textContent = '';
    const head = h('tr', {}, h('thead', {}, t));
    ['method'].concat(D.figures.map(function (f) { return f[0]; })).forEach(function (label, j) {
      const col = j - 1;
      const th = h('th', { scope: 'col', tabindex: 0, 'data-col': col }, head, label);
      if (col === state.sortCol) {
        th.setAttribute('aria-sort', state.sortDir > 0 ? 'ascending' : 'descending');
        th.className = 'sorted';
      }
      onActivate(th, function () {
        if (state.sortCol === col) state.sortDir = -state.sortDir;
        else {
          state.sortCol = col;
          // Shares are better large: they sort largest first.
          state.sortDir = col >= 0 && D.figures[col][1] ? -1 : 1;
        }
        renderTable();
      });
    });
    const body = h('tbody', {}, t);
    const current = method().name;
    sortedMethods().forEach(function (m) {
      const tr = h('tr', { 'data-method': m.name, tabindex: 0 }, body);
      if (m.name === current) tr.className = 'selected';
      const name = h('td', {}, tr);
      h('span', { class: 'swatch', style: 'background:' + m.color }, name);
      h('code', {}, name, m.name);
      m.figures.forEach(function (v, c) { h('td', {}, tr, fmt(v, D.figures[c][1])); });
      onActivate(tr, function () { state.method = m.name; renderSelect(); renderTable(); renderMap(); });
    });
  }

  function viewBox(x0, y0, x1, y1, pad) {
    return (x0 - pad) + ' ' + (-(y1 + pad)) + ' ' + (x1 - x0 + 2 * pad) + ' ' + (y1 - y0 + 2 * pad);
  }

  function floor(svg, labels) {
    s('use', { href: '#floor-' + state.day }, svg);
    if (labels) s('use', { href: '#floor-' + state.day + '-labels' }, svg);
  }

  function pts(list) { return list.map(function (p) { return p[0] + ',' + (-p[1]); }).join(' '); }

  function renderMap() {
    const d = day();
    const m = method();
    const svg = document.getElementById('map');
    svg.textContent = '';
    const b = d.bounds;
    svg.setAttribute('viewBox', viewBox(b[0], b[1], b[2], b[3], 1));
    floor(svg, true);
    const cells = s('g', { fill: '#9a9a9a' }, svg);
    d.cells.forEach(function (c) { s('circle', { cx: c[0], cy: -c[1], r: 0.12 }, cells); });
    const truth = d.points.map(function (p) { return p.truth; });
    const seg = s('g', { stroke: '#707070', 'stroke-width': 0.05 }, svg);
    const known = m.estimates.filter(ok);
    truth.forEach(function (t, i) {
      const e = m.estimates[i];
      if (ok(e)) s('line', { x1: t[0], y1: -t[1], x2: e[0], y2: -e[1] }, seg);
    });
    s('polyline', { points: pts(known), fill: 'none', stroke: m.color, 'stroke-opacity': 0.7, 'stroke-width': 0.1 }, svg);
    const est = s('g', { fill: m.color }, svg);
    known.forEach(function (e) { s('circle', { cx: e[0], cy: -e[1], r: 0.25 }, est); });
    s('polyline', { points: pts(truth), fill: 'none', stroke: '#000', 'stroke-width': 0.1 }, svg);
    truth.forEach(function (t, i) {
      const g = s('g', { class: 'pt', 'data-point': i, tabindex: 0, role: 'button' }, svg);
      s('title', {}, g).textContent = 'test point ' + (i + 1) + ': ' + m.name + ' error ' + fmt(m.errors[i]) + ' m';
      s('circle', { cx: t[0], cy: -t[1], r: 0.7, class: 'hit' }, g);
      s('circle', { cx: t[0], cy: -t[1], r: 0.3, class: 'dot' }, g);
      onActivate(g, function () { openDetail(i); });
    });
    document.getElementById('map-title').textContent =
      'Trajectory on day “' + d.name + '”: ' + m.name + ', RMSE ' + fmt(m.figures[0]) +
      ' m, median ' + fmt(m.figures[4]) + ' m';
    const legend = document.getElementById('map-legend');
    legend.textContent = '';
    legend.append(' Black: the true positions (click one for its detail); ');
    h('span', { class: 'swatch', style: 'background:' + m.color }, legend);
    legend.append(m.name + '’s estimates, a grey line to each one’s true position; grey dots: the model’s cells.');
  }

  function colour(t) {
    const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
    const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
    const f = x - i;
    const c = VIRIDIS[i].map(function (v, k) { return Math.round(v + f * (VIRIDIS[i + 1][k] - v)); });
    return 'rgb(' + c.join(',') + ')';
  }

  function scaled(v, hi) {
    if (!(hi > 0)) return 0;
    if (!state.log) return v / hi;
    if (!(v > 0)) return 0;
    return 1 + Math.log10(v / hi) / DECADES;
  }

  // Median distance from each cell to its nearest other: the side of a cell's square.
  function cellSide(cells) {
    if (cells.length < 2) return 1;
    const near = cells.map(function (a, i) {
      let best = Infinity;
      cells.forEach(function (b, j) {
        if (i !== j) best = Math.min(best, Math.hypot(a[0] - b[0], a[1] - b[1]));
      });
      return best;
    }).sort(function (a, b) { return a - b; });
    return Math.min(3, Math.max(0.2, near[Math.floor(near.length / 2)]));
  }

  function renderScale(lo, hi) {
    const box = document.getElementById('lk-scale');
    box.textContent = '';
    const stops = [];
    for (let k = 0; k <= 10; k++) stops.push(colour(k / 10));
    h('span', {}, box, state.log ? '≤ ' + lo.toExponential(1) : '0');
    h('span', { class: 'bar', style: 'background:linear-gradient(to right,' + stops.join(',') + ')' }, box);
    h('span', {}, box, hi.toPrecision(3));
    const b = h('button', { type: 'button', id: 'lk-toggle' }, box,
      state.log ? 'show on a linear scale' : 'show on a log scale');
    b.addEventListener('click', function () { state.log = !state.log; renderLikelihoods(); });
  }

  function renderLikelihoods() {
    const d = day();
    const p = d.points[state.point];
    const maps = document.getElementById('lk-maps');
    const note = document.getElementById('lk-note');
    maps.textContent = '';
    document.getElementById('lk-scale').textContent = '';
    const L = d.likelihoods;
    if (!L || p.likelihoods === null) {
      note.textContent = 'No likelihood vectors for this test point: results/' + d.name +
        '/likelihoods.json is missing (a test without a model) or does not list its record.';
      return;
    }
    const q = L.queries[p.likelihoods];
    let hi = 0;
    q.forEach(function (v) { if (v) v.forEach(function (x) { if (x > hi) hi = x; }); });
    const lo = hi * Math.pow(10, -DECADES);
    note.textContent = (state.log
      ? 'One log colour scale for the five maps, from ' + lo.toExponential(1) + ' (and below) to ' + hi.toPrecision(3) + ', the largest value of the five. '
      : 'One linear colour scale for the five maps, from 0 to ' + hi.toPrecision(3) + ', the largest value of the five. ') +
      'Each square is a cell; black ring: the true position; white outline: the map’s most likely cell; dots: the main methods’ estimates.';
    renderScale(lo, hi);
    const side = cellSide(L.cells);
    let x0 = p.truth[0], x1 = p.truth[0], y0 = p.truth[1], y1 = p.truth[1];
    L.cells.forEach(function (c) {
      x0 = Math.min(x0, c[0]); x1 = Math.max(x1, c[0]); y0 = Math.min(y0, c[1]); y1 = Math.max(y1, c[1]);
    });
    // At least a third as tall as wide (cells along one corridor): the floor around shows.
    const grow = Math.max(0, (x1 - x0) / 3 - (y1 - y0)) / 2;
    y0 -= grow; y1 += grow;
    const main = d.methods.filter(function (m) { return MAIN.indexOf(m.name) >= 0; });
    L.vectors.forEach(function (name, j) {
      const v = q[j];
      const fig = h('figure', { class: 'lk-map', 'data-vector': name }, maps);
      const svg = s('svg', { viewBox: viewBox(x0, y0, x1, y1, side + 0.5), role: 'img', 'aria-label': name }, fig);
      floor(svg, false);
      const cap = h('figcaption', {}, fig);
      h('b', {}, cap, LABELS[name] || name);
      if (!v) {
        svg.classList.add('absent');
        cap.append(': not computed by this model (no photos)');
        return;
      }
      const g = s('g', { 'fill-opacity': 0.88 }, svg);
      let best = 0;
      v.forEach(function (x, c) {
        if (x > v[best]) best = c;
        const cell = L.cells[c];
        s('rect', {
          x: cell[0] - side / 2, y: -cell[1] - side / 2, width: side, height: side,
          fill: colour(scaled(x, hi)), 'data-value': x,
        }, g);
      });
      const b = L.cells[best];
      s('rect', {
        x: b[0] - side / 2, y: -b[1] - side / 2, width: side, height: side,
        fill: 'none', stroke: '#fff', 'stroke-width': 0.15,
      }, svg);
      main.forEach(function (m) {
        const e = m.estimates[state.point];
        if (ok(e)) s('circle', { cx: e[0], cy: -e[1], r: 0.3, fill: m.color, stroke: '#fff', 'stroke-width': 0.08 }, svg);
      });
      s('circle', { cx: p.truth[0], cy: -p.truth[1], r: 0.55, fill: 'none', stroke: '#fff', 'stroke-width': 0.22 }, svg);
      s('circle', { cx: p.truth[0], cy: -p.truth[1], r: 0.55, fill: 'none', stroke: '#000', 'stroke-width': 0.12 }, svg);
      const id = d.cell_ids[best] !== undefined && L.cells.length === d.cells.length ? d.cell_ids[best] + ' ' : '';
      cap.append(': most likely cell ' + id + xy(b) + ', ' + v[best].toPrecision(3));
    });
  }

  function photoRow(parent, list, cls) {
    const row = h('div', { class: 'photos ' + cls }, parent);
    list.forEach(function (ph) {
      const f = h('figure', {}, row);
      h('img', { src: D.photos[ph[0]], alt: 'photo at heading ' + ph[1] + '°', width: 116, height: 116 }, f);
      h('figcaption', {}, f, ph[1] + '°');
    });
  }

  function openDetail(i) {
    state.point = i;
    const d = day();
    const p = d.points[i];
    document.getElementById('detail-title').textContent = 'Test point ' + (i + 1) + ' of day “' + d.name + '”';
    document.getElementById('detail-where').textContent = 'True position ' + xy(p.truth) +
      ' (query record ' + p.record + ')' + (p.cell ? '; nearest survey cell ' + p.cell[0] + ' at ' + xy(p.cell[1]) : '') + '.';
    const ph = document.getElementById('detail-photos');
    ph.textContent = '';
    if (p.photos.length) {
      h('h3', {}, ph, 'Its photos (day “' + d.name + '”)');
      photoRow(ph, p.photos, 'query');
      h('h3', {}, ph, p.cell
        ? 'Survey photos of cell ' + p.cell[0] + ' (day “' + D.survey_day + '”), nearest in heading'
        : 'No survey cell near this point');
      photoRow(ph, p.survey_photos, 'survey');
    } else {
      h('p', {}, ph, 'No photos: a WiFi-only dataset.');
    }
    const t = document.getElementById('detail-methods');
    t.textContent = '';
    const head = h('tr', {}, h('thead', {}, t));
    ['method', 'estimate', 'error (m)'].forEach(function (c) { h('th', { scope: 'col' }, head, c); });
    const body = h('tbody', {}, t);
    d.methods.slice().sort(function (a, b) {
      const x = a.errors[i], y = b.errors[i];
      return (x === null ? Infinity : x) - (y === null ? Infinity : y);
    }).forEach(function (m) {
      const tr = h('tr', { 'data-method': m.name }, body);
      if (MAIN.indexOf(m.name) >= 0) tr.className = 'main';
      const name = h('td', {}, tr);
      h('span', { class: 'swatch', style: 'background:' + m.color }, name);
      h('code', {}, name, m.name);
      h('td', {}, tr, xy(m.estimates[i]));
      h('td', {}, tr, fmt(m.errors[i]));
    });
    renderLikelihoods();
    const box = document.getElementById('detail');
    box.hidden = false;
    box.scrollTop = 0;
    document.getElementById('detail-close').focus();
  }

  function closeDetail() {
    document.getElementById('detail').hidden = true;
    state.point = null;
  }

  function render() {
    renderDays();
    renderSelect();
    renderTable();
    renderMap();
  }

  document.getElementById('method-select').addEventListener('change', function (e) {
    state.method = e.target.value;
    renderTable();
    renderMap();
  });
  document.getElementById('detail-close').addEventListener('click', closeDetail);
  document.getElementById('detail').addEventListener('click', function (e) {
    if (e.target.id === 'detail') closeDetail();
  });
  document.addEventListener('keydown', function (e) { if (e.key === 'Escape') closeDetail(); });
  render();
  document.body.setAttribute('data-ready', '1');
})();

// What every deconflict page shares (the run report, the sweep and degrade pages, the swarm page): the status object
// the browser tests read (window.deconflictReport), every script error shown on the page, and the build run once.
//
//   var showError = DeconflictPage.start(status);  // status: { ready: false, errors: [], ... } of the page's own
//   DeconflictPage.run(build, status, showError);  // build() returns a promise; status.ready once it settles
//   DeconflictPage.el(tag, attrs, children), .table(head, rows, numericColumns), .isNum(v), .fmt(v, d),
//   .section(main, id, title, toc): the pages' DOM helpers; .layout(title, xTitle, yTitle), .plot(pending, container,
//   id, spec, wide) and .drawInTurn(pending, config, status): Plotly's plots queued, then drawn one by one
(function () {
  'use strict';

  function start(status) {
    window.deconflictReport = status;
    function showError(message) {
      status.errors.push(String(message));
      var box = document.getElementById('errors');
      if (box) {
        box.hidden = false;
        box.textContent = status.errors.join('\n');
      }
    }
    window.addEventListener('error', function (e) { showError(e.message || e); });
    window.addEventListener('unhandledrejection', function (e) { showError(e.reason || 'unhandled rejection'); });
    return showError;
  }

  function run(build, status, showError) {
    try {
      build().then(function () { status.ready = true; }, function (e) { showError(e && e.stack || e); status.ready = true; });
    } catch (e) {
      showError(e && e.stack || e);
      status.ready = true;
    }
  }

  function el(tag, attrs, children) {
    var e = document.createElement(tag);
    if (attrs) {
      Object.keys(attrs).forEach(function (k) {
        if (k === 'text') e.textContent = attrs[k];
        else if (k === 'className') e.className = attrs[k];
        else e.setAttribute(k, attrs[k]);
      });
    }
    (children || []).forEach(function (c) { if (c) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c); });
    return e;
  }

  function isNum(v) { return typeof v === 'number' && isFinite(v); }
  // A number as a table shows it: whole numbers as they are, others to d decimals (2); '\u2013' when not a number.
  function fmt(v, d) {
    if (!isNum(v)) return '\u2013';
    if (Number.isInteger(v) && d === undefined) return String(v);
    return v.toFixed(d === undefined ? 2 : d);
  }

  var FONT = { family: 'system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif', size: 12 };
  // A plot's layout: its title at the top left, axis titles, the legend above the plot.
  function layout(title, xTitle, yTitle) {
    return {
      title: { text: title, font: { size: 14 }, x: 0.01, xanchor: 'left', y: 0.98, yanchor: 'top' },
      font: FONT, margin: { l: 64, r: 16, t: 64, b: 56 },
      xaxis: { title: { text: xTitle }, zeroline: false, automargin: true },
      yaxis: { title: { text: yTitle }, zeroline: false, automargin: true },
      legend: { orientation: 'h', x: 0, y: 1.0, yanchor: 'bottom', font: { size: 11 } },
      hovermode: 'closest'
    };
  }

  // A plot container appended to `container`, its spec ({ kind, traces, layout }) queued in `pending` for drawInTurn.
  function plot(pending, container, id, spec, wide) {
    var div = el('div', { className: 'plot' + (wide ? ' wide' : ''), id: id, 'data-kind': spec.kind });
    container.appendChild(div);
    pending.push({ div: div, spec: spec });
  }

  function table(head, rows, numeric) {
    var t = el('table');
    t.appendChild(el('thead', null, [el('tr', null, head.map(function (h) { return el('th', { text: h }); }))]));
    var body = el('tbody');
    rows.forEach(function (r) {
      body.appendChild(el('tr', null, r.map(function (c, i) {
        var td = el('td', { className: numeric && numeric.indexOf(i) >= 0 ? 'num' : '' });
        if (c && c.nodeType) td.appendChild(c); else td.textContent = c;
        return td;
      })));
    });
    t.appendChild(body);
    return t;
  }

  // A titled block of the page, linked from the table of contents.
  function section(main, id, title, toc) {
    var s = el('section', { className: 'block', id: id }, [el('h2', { text: title })]);
    main.appendChild(s);
    if (toc) toc.appendChild(el('a', { href: '#' + id, text: title }));
    return s;
  }

  // Plotly draws each pending plot ({ div, spec: { traces, layout } }) in turn, yielding to the browser in between so
  // the page shows and scrolls while it draws; status counts the plots and traces drawn.
  function drawInTurn(pending, config, status) {
    var chain = Promise.resolve();
    pending.forEach(function (p) {
      chain = chain.then(function () {
        return new Promise(function (resolve) { setTimeout(resolve, 0); });
      }).then(function () {
        return Plotly.newPlot(p.div, p.spec.traces, p.spec.layout, config).then(function () {
          status.plots += 1;
          status.traces += p.spec.traces.length;
        });
      });
    });
    return chain;
  }

  window.DeconflictPage = { start: start, run: run, el: el, isNum: isNum, table: table, section: section, drawInTurn: drawInTurn,
    fmt: fmt, layout: layout, plot: plot };
})();

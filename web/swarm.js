// deconflict report of swarm runs: draws the page from the JSON in #page-data (written by deconflict::report,
// swarm_page.cpp). The animation shows the first run's aircraft at the frames the data holds (the trace decimated);
// every count and rate shown is summary.json's or read from pairs.csv and arrivals.csv; the conflicts at a frame
// were found by the writer. Runs offline; Plotly is inlined above. Lengths metres, times seconds.
(function () {
  'use strict';

  var status = { ready: false, plots: 0, traces: 0, errors: [], kind: null, frame: -1, frames: 0, drawnFrame: null };
  var showError = DeconflictPage.start(status);  // web/page.js

  var el = DeconflictPage.el, isNum = DeconflictPage.isNum, table = DeconflictPage.table, fmt = DeconflictPage.fmt;
  var section = DeconflictPage.section, layout = DeconflictPage.layout;
  var CONFIG = { responsive: true, displaylogo: false, scrollZoom: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
  // The run report's phase colours; scripted aircraft grey.
  var PHASES = [['n', 'nominal', '#1f77b4'], ['a', 'avoiding', '#d62728'], ['h', 'holding', '#ff7f0e'],
    ['r', 'recovering', '#2ca02c'], ['-', 'scripted', '#6b6b6b'], ['x', 'arrived', '#c9ced6']];
  var CONFLICT_COLOR = '#e69a00';
  var R_SAFE_COLOR = '#c0392b';
  var NMAC_COLOR = '#6a1b9a';
  var STRATEGY_COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#17becf', '#e377c2', '#7f7f7f'];
  var CIRCLE_SIDES = 24;

  var data = JSON.parse(document.getElementById('page-data').textContent);
  status.kind = data.kind;
  var anim = data.animated;
  var first = data.runs[0].summary;
  var pending = [];

  function plot(container, id, spec, wide) { DeconflictPage.plot(pending, container, id, spec, wide); }
  function workloadText(s) {
    var w = s.workload;
    if (!w) return 'scenario ' + s.scenario;
    return w.name + (w.name === 'flows' ? ' at ' + w.density_per_km3 + ' aircraft per km\u00b3' : '') + ', seed ' + w.seed;
  }

  // ---------------------------------------------------------------- the animation

  // What frame k draws: the aircraft by phase, the r_safe outline about every aircraft in conflict (and apart, those
  // losing separation), and the losses that had begun by then.
  function frameState(k) {
    var f = anim.frames[k], t = f.t_s;
    var byPhase = {};
    PHASES.forEach(function (p) { byPhase[p[0]] = { x: [], y: [], text: [] }; });
    for (var i = 0; i < anim.ids.length; i++) {
      var code = f.phase.charAt(i), xi = f.x[i], yi = f.y[i];
      if (code === ' ' || xi === null || yi === null) continue;
      var b = byPhase[code] || byPhase.n;
      b.x.push(xi); b.y.push(yi);
      b.text.push(anim.ids[i] + ' z ' + f.z[i] + ' m');
    }
    function circles(list) {
      var x = [], y = [];
      list.forEach(function (i) {
        for (var s = 0; s <= CIRCLE_SIDES; s++) {
          var a = 2 * Math.PI * s / CIRCLE_SIDES;
          x.push(f.x[i] + anim.r_safe_m * Math.cos(a));
          y.push(f.y[i] + anim.r_safe_m * Math.sin(a));
        }
        x.push(null); y.push(null);
      });
      return { x: x, y: y };
    }
    var begun = anim.losses.filter(function (l) { return isNum(l.x_m) && l.first_s <= t; });
    return { index: k, t_s: t, byPhase: byPhase, conflict: circles(f.conflict), losing: circles(f.losing),
      conflictCount: f.conflict.length, losingCount: f.losing.length, begun: begun };
  }

  function frameFigure(st) {
    var traces = PHASES.map(function (p) {
      var b = st.byPhase[p[0]];
      return { type: 'scattergl', mode: 'markers', name: p[1], x: b.x, y: b.y, text: b.text,
        marker: { size: anim.ids.length > 2000 ? 3 : 6, color: p[2] }, hovertemplate: '%{text}<extra>' + p[1] + '</extra>' };
    });
    traces.push({ type: 'scattergl', mode: 'lines', name: 'r_safe about aircraft in conflict', x: st.conflict.x, y: st.conflict.y,
      line: { color: CONFLICT_COLOR, width: 1 }, hoverinfo: 'skip', connectgaps: false });
    traces.push({ type: 'scattergl', mode: 'lines', name: 'r_safe about aircraft losing separation', x: st.losing.x, y: st.losing.y,
      line: { color: R_SAFE_COLOR, width: 2 }, hoverinfo: 'skip', connectgaps: false });
    [['loss of separation', false, R_SAFE_COLOR], ['near collision', true, NMAC_COLOR]].forEach(function (m) {
      var ls = st.begun.filter(function (l) { return l.nmac === m[1]; });
      traces.push({ type: 'scattergl', mode: 'markers', name: m[0] + 's so far', x: ls.map(function (l) { return l.x_m; }),
        y: ls.map(function (l) { return l.y_m; }),
        text: ls.map(function (l) { return l.a + ' \u2013 ' + l.b + ': ' + fmt(l.d_min_m, 1) + ' m at ' + fmt(l.t_d_min_s, 1) + ' s'; }),
        marker: { symbol: 'x', size: 9, color: m[2] }, hovertemplate: '%{text}<extra>' + m[0] + '</extra>' });
    });
    var lay = layout('', 'x (m)', 'y (m)');
    lay.margin = { l: 70, r: 16, t: 40, b: 50 };
    lay.uirevision = 'swarm';
    if (anim.range_m) {
      lay.xaxis.range = anim.range_m.x;
      lay.yaxis.range = anim.range_m.y;
    }
    lay.yaxis.scaleanchor = 'x';
    lay.yaxis.scaleratio = 1;
    return { traces: traces, layout: lay };
  }

  function animationSection(main, toc) {
    var s = section(main, 'animation', 'Every aircraft, seen from above', toc);
    var n = anim.frames.length;
    s.appendChild(el('p', { className: 'note', text: 'Colour: the phase of each aircraft\'s strategy (grey: scripted; light grey: arrived, ' +
      'flying on past its destination). Orange circles: ' +
      'r_safe (' + anim.r_safe_m + ' m) about every aircraft closer than ' + anim.conflict_m + ' m to another at that instant (in conflict); ' +
      'red: closer than r_safe (losing separation). Crosses: every loss of separation begun by then, where its pair was at its closest ' +
      'approach (purple: near collisions). ' + n + ' frames, one every ' + fmt(anim.interval_s, 1) + ' s of the trace, ' +
      (anim.every > 1 ? 'every ' + anim.every + '-th of the ' + anim.traced + ' traced aircraft' : 'all ' + anim.traced + ' traced aircraft') +
      ' (of ' + first.aircraft + '): the page draws at most ' + data.limits.max_frame_points + ' aircraft-frames; trace.csv holds every sample.' }));
    var slider = el('input', { type: 'range', min: '0', max: String(n - 1), step: '1', 'aria-label': 'time', id: 'swarm-slider' });
    var readout = el('span', { className: 'swarm-time', id: 'swarm-time' });
    var play = el('button', { type: 'button', text: 'play', id: 'swarm-play' });
    s.appendChild(el('div', { className: 'swarm-controls' }, [play, slider, readout]));
    var div = el('div', { className: 'plot animation', id: 'swarm-animation', 'data-kind': 'animation' });
    s.appendChild(div);
    status.frames = n;
    var drawing = Promise.resolve(), timer = null;

    function show(k) {
      k = Math.max(0, Math.min(n - 1, Math.round(k)));
      var st = frameState(k), fig = frameFigure(st);
      slider.value = String(k);
      readout.textContent = 't = ' + fmt(st.t_s, 1) + ' s: ' + st.conflictCount + ' in conflict, ' + st.losingCount +
        ' losing separation, ' + st.begun.length + ' losses so far';
      status.frame = k;
      drawing = drawing.then(function () { return Plotly.react(div, fig.traces, fig.layout, CONFIG); }).then(function () {
        status.drawnFrame = k;
      });
      return drawing;
    }
    slider.addEventListener('input', function () { show(Number(slider.value)); });
    play.addEventListener('click', function () {
      if (timer) { clearInterval(timer); timer = null; play.textContent = 'play'; return; }
      if (Number(slider.value) >= n - 1) show(0);
      play.textContent = 'pause';
      timer = setInterval(function () {
        var next = Number(slider.value) + 1;
        if (next >= n - 1) { clearInterval(timer); timer = null; play.textContent = 'play'; next = n - 1; }
        show(next);
      }, 250);
    });
    window.deconflictSwarm = { show: show, state: frameState, drawn: function () { return drawing; } };
    pending.push({ div: div, spec: { kind: 'animation', traces: [], layout: {} }, draw: function () { return show(0); } });
  }

  // ---------------------------------------------------------------- losses per flight hour

  function lossesSection(main, toc) {
    var s = section(main, 'losses', 'Losses of separation per flight hour', toc);
    var r = anim.rate;
    s.appendChild(el('p', { className: 'note', text: 'A loss of separation: a pair with an equipped aircraft whose separation fell below r_safe ' +
      '(counted once, when it began); per flight hour of the equipped aircraft, each flown to its arrival or the end. At the end: ' +
      first.los_pairs + ' losing pairs (' + first.nmac_pairs + ' near collisions) in ' + fmt(first.flight_hours, 3) + ' flight hours, ' +
      fmt(first.los_per_flight_hour, 3) + ' per flight hour (summary.json).' }));
    var plots = el('div', { className: 'plots' });
    s.appendChild(plots);
    plot(plots, 'rate-over-time', { kind: 'rate', traces: [
      { type: 'scatter', mode: 'lines', name: 'losses per flight hour so far', x: r.t_s, y: r.los_per_flight_hour, line: { color: R_SAFE_COLOR } },
      { type: 'scatter', mode: 'lines', name: 'losing pairs so far', x: r.t_s, y: r.los_pairs, yaxis: 'y2', line: { color: '#555', dash: 'dot' } },
      { type: 'scatter', mode: 'lines', name: 'near collisions so far', x: r.t_s, y: r.nmac_pairs, yaxis: 'y2', line: { color: NMAC_COLOR, dash: 'dash' } }],
      layout: Object.assign(layout('Losses per flight hour as the run went on (' + data.runs[0].dir + ')', 't (s)', 'losses per flight hour'),
        { yaxis2: { title: { text: 'pairs' }, overlaying: 'y', side: 'right', rangemode: 'tozero' }, margin: { l: 64, r: 64, t: 64, b: 56 } }) });
    if (data.density.length) {
      plot(plots, 'rate-by-density', { kind: 'density', traces: data.density.map(function (d, k) {
        return { type: 'scatter', mode: 'lines+markers', name: d.strategy, x: d.density_per_km3, y: d.los_per_flight_hour,
          marker: { size: 8, color: STRATEGY_COLORS[k % STRATEGY_COLORS.length] }, line: { color: STRATEGY_COLORS[k % STRATEGY_COLORS.length] },
          text: d.los_pairs.map(function (n, i) { return n + ' pairs in ' + fmt(d.flight_hours[i], 2) + ' h'; }),
          hovertemplate: d.strategy + ' at %{x} per km\u00b3: %{y:.3f} per flight hour (%{text})<extra></extra>' };
      }), layout: Object.assign(layout('flows: losses per flight hour against density, per strategy', 'density (aircraft per km\u00b3, log)',
        'losses per flight hour'), { xaxis: { type: 'log', title: { text: 'density (aircraft per km\u00b3, log)' }, automargin: true } }) });
      s.appendChild(el('h3', { text: 'Where losses begin' }));
      s.appendChild(table(['strategy', 'densities flown (per km\u00b3)', 'highest without a loss', 'lowest with a loss'],
        data.density.map(function (d) {
          return [d.strategy, d.density_per_km3.join(', '), d.no_losses_at_density_per_km3 === null ? 'none flown' : String(d.no_losses_at_density_per_km3),
            d.losses_from_density_per_km3 === null ? 'none flown' : String(d.losses_from_density_per_km3)];
        }), [2, 3]));
      s.appendChild(el('p', { className: 'note', text: 'Runs of one strategy at one density are pooled (losses and flight hours summed). ' +
        'Losses begin between the two densities of a row; "none flown" where every density flown has losses (or none has).' }));
    }
    var shown = anim.losses.slice(0, 200);
    var details = el('details', { id: 'loss-list' }, [el('summary', { text: 'Losing pairs of ' + data.runs[0].dir + ': ' +
      (anim.losses.length > shown.length ? 'the first ' + shown.length + ' of ' + anim.losses.length : anim.losses.length) +
      ' (a row shows its loss in the animation)' })]);
    s.appendChild(details);
    var t = table(['a', 'b', 'kind', 'd_min (m)', 't at d_min (s)', 'began (s)', 'near collision'], shown.map(function (l) {
      return [l.a, l.b, l.kind, fmt(l.d_min_m, 1), fmt(l.t_d_min_s, 1), fmt(l.first_s, 1), l.nmac ? 'yes' : 'no'];
    }), [3, 4, 5]);
    t.id = 'loss-table';
    // A row moves the animation to the frame nearest its closest approach.
    Array.prototype.forEach.call(t.querySelectorAll('tbody tr'), function (tr, i) {
      tr.className = 'jump';
      tr.title = 'show in the animation';
      tr.addEventListener('click', function () {
        var best = 0;
        anim.frames.forEach(function (f, k) { if (Math.abs(f.t_s - shown[i].t_d_min_s) < Math.abs(anim.frames[best].t_s - shown[i].t_d_min_s)) best = k; });
        window.deconflictSwarm.show(best);
        document.getElementById('animation').scrollIntoView();
      });
    });
    details.appendChild(t);
  }

  // ---------------------------------------------------------------- arrivals

  function arrivalsSection(main, toc) {
    var s = section(main, 'arrivals', 'Arrivals', toc);
    var a = anim.arrivals, arrived = [], ratios = [];
    a.arrived.forEach(function (v, i) { if (v) { arrived.push(a.arrival_s[i]); ratios.push(a.arrival_ratio[i]); } });
    arrived.sort(function (x, y) { return x - y; });
    s.appendChild(table(['aircraft with a route', 'arrived', 'not arrived', 'without a destination', 'last arrival (s)',
      'latest arrival / straight-line time', 'mean extra distance (m)', 'mean extra time (s)'],
      [[String(a.id.length), String(first.arrived), String(first.not_arrived), String(first.without_destination), fmt(first.last_arrival_s, 1),
        fmt(first.max_arrival_ratio, 3), fmt(first.mean_extra_distance_m, 1), fmt(first.mean_extra_time_s, 1)]], [0, 1, 2, 3, 4, 5, 6, 7]))
      .id = 'arrival-counts';
    s.appendChild(el('p', { className: 'note', text: 'Arrived: within the arrival radius of its last waypoint before the time limit. ' +
      'An aircraft that did not (stuck, orbiting, past its waypoint outside the radius) is counted, never hidden. Finish time: arrival over ' +
      'the route\'s straight-line time at its speed.' }));
    var plots = el('div', { className: 'plots' });
    s.appendChild(plots);
    plot(plots, 'arrivals-over-time', { kind: 'arrivals', traces: [{ type: 'scatter', mode: 'lines', name: 'arrived', line: { shape: 'hv', color: '#1b7a1b' },
      x: [0].concat(arrived), y: [0].concat(arrived.map(function (_, i) { return i + 1; })) },
    { type: 'scatter', mode: 'lines', name: 'aircraft with a route', x: [0, first.simulated_s], y: [a.id.length, a.id.length], line: { color: '#888', dash: 'dot' } }],
    layout: layout('Arrivals as the run went on: ' + first.arrived + ' of ' + a.id.length + ' arrived', 't (s)', 'aircraft arrived') });
    plot(plots, 'finish-ratio', { kind: 'finish', traces: [{ type: 'histogram', name: 'arrived aircraft', x: ratios, marker: { color: '#1f77b4' },
      hovertemplate: 'arrival / straight-line %{x}: %{y}<extra></extra>' }],
    layout: Object.assign(layout('Finish time over the straight-line time (arrived aircraft)', 'arrival / straight-line time', 'aircraft'),
      { shapes: [{ type: 'line', x0: 1.3, x1: 1.3, yref: 'paper', y0: 0, y1: 1, line: { color: R_SAFE_COLOR, dash: 'dash' } }],
        annotations: [{ x: 1.3, yref: 'paper', y: 1, text: '1.3 (issue 17\'s target)', showarrow: false, xanchor: 'left', font: { size: 11, color: R_SAFE_COLOR } }] }) });
    var missing = a.id.filter(function (_, i) { return !a.arrived[i]; });
    if (missing.length) {
      var d = el('details', null, [el('summary', { text: missing.length + ' not arrived' })]);
      d.appendChild(el('p', { id: 'not-arrived', text: missing.join(', ') }));
      s.appendChild(d);
    }
  }

  // ---------------------------------------------------------------- the runs

  function runsSection(main, toc) {
    var s = section(main, 'runs', data.runs.length > 1 ? 'The ' + data.runs.length + ' runs' : 'The run', toc);
    var t = table(['directory', 'workload', 'strategy', 'aircraft', 'min separation (m)', 'losing pairs', 'near collisions', 'flight hours',
      'losses per flight hour', 'arrived', 'not arrived', 'decision p50 / p99 (us)', 'simulated s per wall s'],
      data.runs.map(function (r) {
        var m = r.summary;
        return [r.dir, workloadText(m), m.strategy, String(m.aircraft), fmt(m.min_separation_m, 1), String(m.los_pairs), String(m.nmac_pairs),
          fmt(m.flight_hours, 3), fmt(m.los_per_flight_hour, 3), String(m.arrived), String(m.not_arrived),
          fmt(m.agent_decision_us.p50, 2) + ' / ' + fmt(m.agent_decision_us.p99, 2), fmt(m.sim_s_per_wall_s, 2)];
      }), [3, 4, 5, 6, 7, 8, 9, 10, 11, 12]);
    t.id = 'runs-table';
    s.appendChild(t);
    s.appendChild(el('p', { className: 'note', text: 'Every figure is the run\'s summary.json. The animation, the losing pairs and the arrivals are of the first run, ' +
      data.runs[0].dir + '. Wall-time figures depend on the machine and its load.' }));
  }

  // ---------------------------------------------------------------- the page

  function build() {
    var main = document.getElementById('page');
    main.textContent = '';
    var toc = document.getElementById('toc');
    if (data.kind !== 'swarm') throw new Error('unknown page kind ' + data.kind);
    document.getElementById('lede').textContent = workloadText(first) + '; ' + first.aircraft + ' aircraft (' + first.equipped + ' equipped) flying ' +
      first.strategy + ' for ' + fmt(first.simulated_s, 0) + ' s; r_safe ' + first.r_safe_m + ' m. ' + first.los_pairs + ' losses of separation, ' +
      first.nmac_pairs + ' near collisions (below 0.1 r_safe); ' + first.arrived + ' arrived, ' + first.not_arrived + ' not.';
    animationSection(main, toc);
    lossesSection(main, toc);
    arrivalsSection(main, toc);
    runsSection(main, toc);
    document.getElementById('footer').textContent = 'Made by deconflict report from ' + data.runs.map(function (r) { return r.dir; }).join(', ') +
      ' (summary.json, pairs.csv, arrivals.csv and trace.csv of the first). Self-contained: works offline.';
    // The animation draws itself (its first frame); the others are Plotly plots drawn in turn.
    var anim0 = pending.filter(function (p) { return p.draw; });
    var plots = pending.filter(function (p) { return !p.draw; });
    return anim0[0].draw().then(function () { status.plots += 1; }).then(function () {
      return DeconflictPage.drawInTurn(plots, CONFIG, status);
    });
  }

  DeconflictPage.run(build, status, showError);
})();

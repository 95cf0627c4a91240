// deconflict report: draws the page from the JSON in #report-data (written by deconflict::report). Runs offline;
// Plotly is inlined above. Angles in the data are degrees (as in trace.csv), lengths metres, times seconds.
(function () {
  'use strict';

  var status = { ready: false, plots: 0, traces: 0, errors: [], timings: [], snapshots: {} };
  var showError = DeconflictPage.start(status);  // web/page.js

  var PHASE_COLORS = { nominal: '#1f77b4', avoiding: '#d62728', holding: '#ff7f0e', recovering: '#2ca02c' };
  var INTRUDER_COLORS = ['#6b6b6b', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f00', '#393b79'];
  // Colour means phase on every plot; runs are told apart by their dash everywhere and, where nothing else is
  // coloured (commands, attitude), by a colour that is never a phase's.
  var RUN_COLORS = ['#1d232b', '#9467bd', '#8c564b', '#17becf', '#bcbd22', '#7f7f7f', '#393b79', '#7f7f00'];
  var RUN_DASH = ['solid', 'dot', 'dashdot', 'longdash', 'longdashdot'];
  var REQUESTED_COLOR = '#e377c2';
  var R_SAFE_COLOR = '#c0392b';
  var ALERT_COLOR = '#e69a00';
  var LIMIT_COLOR = '#7a7a7a';
  var CONFIG = { responsive: true, displaylogo: false, scrollZoom: false };
  var FONT = { family: 'system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif', size: 12 };

  var data = JSON.parse(document.getElementById('report-data').textContent);
  var vocab = data.vocabulary;

  // ---------------------------------------------------------------- small helpers

  var el = DeconflictPage.el, isNum = DeconflictPage.isNum;  // web/page.js (el also takes text children)

  function fmt(v, decimals) {
    if (v === null || v === undefined) return '\u2013';
    if (typeof v === 'boolean') return v ? 'yes' : 'no';
    if (typeof v !== 'number') return String(v);
    if (decimals === undefined) decimals = Math.abs(v) >= 100 ? 1 : 2;
    if (Number.isInteger(v)) return String(v);
    return v.toFixed(decimals);
  }

  // Unit of a key from its suffix, as in the files (STYLE 3).
  function unitOf(key) {
    var suffixes = [['_deg_s', 'deg/s'], ['_rad_s', 'rad/s'], ['_mps2', 'm/s\u00b2'], ['_mps', 'm/s'], ['_deg', 'deg'],
      ['_rad', 'rad'], ['_m', 'm'], ['_s', 's']];
    for (var i = 0; i < suffixes.length; i++) {
      var s = suffixes[i][0];
      if (key.length > s.length && key.slice(-s.length) === s) return suffixes[i][1];
    }
    return '';
  }

  function slug(s) { return String(s).replace(/[^A-Za-z0-9_-]+/g, '-'); }

  function runName(section, run, what) {
    return section.runs.length > 1 ? run.label + ': ' + what : what;
  }

  function limitValue(run, key) {
    var limits = run.summary && run.summary.limits;
    return limits && isNum(limits[key]) ? limits[key] : null;
  }

  // A horizontal line as a trace (so it shows in the legend and on hover) spanning a run's time.
  function hline(t, value, name, color, dash, group, showlegend) {
    if (!isNum(value) || !t || !t.length) return null;
    return {
      type: 'scatter', mode: 'lines', name: name, x: [t[0], t[t.length - 1]], y: [value, value],
      line: { color: color, dash: dash || 'dash', width: 1.2 }, legendgroup: group || name,
      showlegend: showlegend !== false,
      hovertemplate: name + ': %{y:.2f}<extra></extra>'
    };
  }

  // Splits a path into one polyline per phase; consecutive segments share their boundary sample so the path
  // stays continuous, and null samples separate segments of the same phase.
  function phaseSegments(run, xs, ys, zs) {
    var codes = run.ownship.phase;
    var t = run.t;
    var out = {};
    var order = [];
    function seg(code) {
      var name = vocab.phase[code] || String(code);
      if (!out[name]) {
        out[name] = { x: [], y: [], z: [], t: [] };
        order.push(name);
      }
      return out[name];
    }
    function push(s, k) {
      s.x.push(xs[k]); s.y.push(ys[k]); if (zs) s.z.push(zs[k]); s.t.push(t[k]);
    }
    function gap(s) {
      s.x.push(null); s.y.push(null); if (zs) s.z.push(null); s.t.push(null);
    }
    for (var k = 0; k < codes.length; k++) {
      if (k > 0 && codes[k] !== codes[k - 1]) {
        var prev = seg(codes[k - 1]);
        push(prev, k);
        gap(prev);
      }
      push(seg(codes[k]), k);
    }
    var phases = vocab.phase.filter(function (p) { return out[p]; });
    return phases.map(function (p) { return { phase: p, points: out[p] }; });
  }

  // Breaks a wrapped angle series (deg) where it jumps across +-180 so no vertical line is drawn.
  function breakWraps(t, values) {
    var x = [], y = [];
    for (var k = 0; k < values.length; k++) {
      if (k > 0 && isNum(values[k]) && isNum(values[k - 1]) && Math.abs(values[k] - values[k - 1]) > 180) {
        x.push(null); y.push(null);
      }
      x.push(t[k]); y.push(values[k]);
    }
    return { x: x, y: y };
  }

  // The phases of a section's runs on a time plot. One run: its phases shade the plot. Several runs: each run's
  // phases are a strip of its own above the plot, labelled with the run, so no run's phases stand for another's.
  // The lowest strip stays clear of the top tick label, which is centred on the plot area's top edge.
  var STRIP_PX = 9, STRIP_GAP_PX = 3, STRIP_BASE_PX = 10;
  function stripsHeight(section) {
    return section.runs.length > 1 ? section.runs.length * (STRIP_PX + STRIP_GAP_PX) + STRIP_BASE_PX : 0;
  }
  function addPhaseShading(layout, section) {
    var several = section.runs.length > 1;
    layout.shapes = layout.shapes || [];
    layout.annotations = layout.annotations || [];
    section.runs.forEach(function (run, r) {
      var y0 = (section.runs.length - 1 - r) * (STRIP_PX + STRIP_GAP_PX) + STRIP_BASE_PX;
      (run.phases || []).filter(function (p) { return p.phase !== 'nominal'; }).forEach(function (p) {
        var shape = {
          type: 'rect', name: 'phase ' + p.phase + ' of ' + run.label, xref: 'x', yref: 'paper', x0: p.start_s, x1: p.end_s,
          fillcolor: PHASE_COLORS[p.phase] || '#999', line: { width: 0 }, layer: 'below'
        };
        if (several) {
          shape.ysizemode = 'pixel'; shape.yanchor = 1; shape.y0 = y0; shape.y1 = y0 + STRIP_PX; shape.opacity = 0.55;
        } else {
          shape.y0 = 0; shape.y1 = 1; shape.opacity = 0.1;
        }
        layout.shapes.push(shape);
      });
      if (several) {
        layout.annotations.push({ name: 'phase strip of ' + run.label, xref: 'paper', yref: 'paper', x: 0, y: 1,
          yshift: y0 + STRIP_PX / 2, xanchor: 'right', yanchor: 'middle', showarrow: false, text: run.label + ' ',
          font: { size: 9, color: '#5b6470' } });
      }
    });
    layout.margin.t += stripsHeight(section);
  }

  function sphere(center, radius, name, color) {
    var nu = 28, nv = 15, x = [], y = [], z = [];
    for (var i = 0; i < nv; i++) {
      var v = Math.PI * i / (nv - 1);
      var rx = [], ry = [], rz = [];
      for (var j = 0; j < nu; j++) {
        var u = 2 * Math.PI * j / (nu - 1);
        rx.push(center[0] + radius * Math.sin(v) * Math.cos(u));
        ry.push(center[1] + radius * Math.sin(v) * Math.sin(u));
        rz.push(center[2] + radius * Math.cos(v));
      }
      x.push(rx); y.push(ry); z.push(rz);
    }
    return {
      type: 'surface', name: name, x: x, y: y, z: z, showscale: false, opacity: 0.18,
      colorscale: [[0, color], [1, color]], showlegend: true, hoverinfo: 'name',
      contours: { x: { highlight: false }, y: { highlight: false }, z: { highlight: false } }
    };
  }

  function circle(center, radius, color, dash) {
    return {
      type: 'circle', xref: 'x', yref: 'y', x0: center[0] - radius, x1: center[0] + radius,
      y0: center[1] - radius, y1: center[1] + radius, line: { color: color, dash: dash, width: 1.2 }, layer: 'below'
    };
  }

  // Equal scales on the three axes (spheres look round) unless an axis spans less than a quarter of the longest,
  // which is then stretched so that a climb or a dive stays visible.
  function aspectRatio(traces) {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    traces.forEach(function (t) {
      [t.x, t.y, t.z].forEach(function (values, axis) {
        (values || []).forEach(function (v) {
          (Array.isArray(v) ? v : [v]).forEach(function (w) {
            if (isNum(w)) { lo[axis] = Math.min(lo[axis], w); hi[axis] = Math.max(hi[axis], w); }
          });
        });
      });
    });
    var span = lo.map(function (l, i) { return isFinite(l) ? Math.max(hi[i] - l, 1) : 1; });
    var longest = Math.max(span[0], span[1], span[2]);
    var r = span.map(function (d) { return Math.max(d / longest, 0.25); });
    return { x: r[0], y: r[1], z: r[2] };
  }

  // A plot's title is a caption above it, outside Plotly, where the toolbar cannot cover it (addSection takes it
  // from layout.title); the top margin keeps room for the toolbar itself.
  var TOOLBAR_PX = 30;
  function baseLayout(title, xTitle, yTitle) {
    return {
      title: { text: title },
      font: FONT,
      margin: { l: 70, r: 20, t: TOOLBAR_PX, b: 90 },
      hovermode: 'closest',
      // At the figure's bottom edge; fitLegend then makes the bottom margin hold it below the x axis's title.
      legend: { orientation: 'h', x: 0, xanchor: 'left', yref: 'container', y: 0, yanchor: 'bottom', font: { size: 11 } },
      xaxis: { title: { text: xTitle }, zeroline: false },
      yaxis: { title: { text: yTitle }, zeroline: false }
    };
  }

  // What the strategy saw (reports.csv) as dots beside the true paths: one trace per UAV with reports.
  function reportTraces(section, run, r, threeD) {
    return (run.reports || []).filter(function (rep) { return rep.t && rep.t.length; }).map(function (rep) {
      var color = rep.uav === 0 ? PHASE_COLORS.nominal : INTRUDER_COLORS[(rep.uav - 1) % INTRUDER_COLORS.length];
      var name = runName(section, run, (rep.uav === 0 ? 'navigation estimate of ' : 'reports of ') + rep.id);
      var age = rep.t.map(function (t, k) { return isNum(rep.report_time_s[k]) ? t - rep.report_time_s[k] : null; });
      var trace = {
        type: threeD ? 'scatter3d' : 'scatter', mode: 'markers', name: name, x: rep.x_m, y: rep.y_m,
        customdata: rep.t.map(function (t, k) { return [t, age[k]]; }),
        marker: { color: color, size: threeD ? 2.5 : 5, opacity: 0.65, symbol: threeD ? 'circle' : 'circle-open' },
        legendgroup: 'reports-' + r + '-' + rep.uav,
        hovertemplate: name + '<br>decision t %{customdata[0]:.2f} s<br>report age %{customdata[1]:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m' +
          (threeD ? '<br>z %{z:.1f} m' : '') + '<extra></extra>'
      };
      if (threeD) trace.z = rep.z_m;
      return trace;
    });
  }

  // ---------------------------------------------------------------- the plots of one section (one scenario)

  function trajectory3d(section) {
    var traces = [];
    section.runs.forEach(function (run, r) {
      var o = run.ownship;
      var dash = RUN_DASH[r % RUN_DASH.length];
      if (r === 0 && o.plan_x_m) {
        traces.push({
          type: 'scatter3d', mode: 'lines', name: o.id + ' plan', x: o.plan_x_m, y: o.plan_y_m, z: o.plan_z_m,
          customdata: run.t, line: { color: '#222', width: 3, dash: 'dash' },
          hovertemplate: o.id + ' plan<br>t %{customdata:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m<br>z %{z:.1f} m<extra></extra>'
        });
      }
      phaseSegments(run, o.x_m, o.y_m, o.z_m).forEach(function (s) {
        var name = runName(section, run, o.id + ' ' + s.phase);
        traces.push({
          type: 'scatter3d', mode: 'lines', name: name, x: s.points.x, y: s.points.y, z: s.points.z,
          customdata: s.points.t, line: { color: PHASE_COLORS[s.phase], width: 6, dash: dash },
          legendgroup: 'phase-' + s.phase,
          hovertemplate: name + '<br>t %{customdata:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m<br>z %{z:.1f} m<extra></extra>'
        });
      });
      run.intruders.forEach(function (b, i) {
        var name = runName(section, run, 'intruder ' + b.id);
        traces.push({
          type: 'scatter3d', mode: 'lines', name: name, x: b.x_m, y: b.y_m, z: b.z_m, customdata: run.t,
          line: { color: INTRUDER_COLORS[i % INTRUDER_COLORS.length], width: 4, dash: dash },
          hovertemplate: name + '<br>t %{customdata:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m<br>z %{z:.1f} m<extra></extra>'
        });
      });
      reportTraces(section, run, r, true).forEach(function (t) { traces.push(t); });
      var c = run.closest;
      if (c && c.intruder_m) {
        var s = run.summary || {};
        var label = runName(section, run, 'closest approach, t ' + fmt(c.t_s) + ' s, d_min ' + fmt(c.d_m) + ' m');
        traces.push({
          type: 'scatter3d', mode: 'lines+markers', name: label,
          x: [c.ownship_m[0], c.intruder_m[0]], y: [c.ownship_m[1], c.intruder_m[1]], z: [c.ownship_m[2], c.intruder_m[2]],
          line: { color: '#000', width: 2 }, marker: { size: 4, color: ['#1f77b4', '#000'] },
          hovertemplate: label + '<br>x %{x:.1f} m<br>y %{y:.1f} m<br>z %{z:.1f} m<extra></extra>'
        });
        if (r === 0 && isNum(s.alert_threshold_m)) {
          traces.push(sphere(c.intruder_m, s.alert_threshold_m, 'alert sphere A_t = ' + fmt(s.alert_threshold_m) + ' m', ALERT_COLOR));
        }
        if (r === 0 && isNum(s.r_safe_m)) {
          traces.push(sphere(c.intruder_m, s.r_safe_m, 'safety sphere r_safe = ' + fmt(s.r_safe_m) + ' m', R_SAFE_COLOR));
        }
      }
    });
    var layout = {
      title: { text: '3-D trajectories (spheres about the intruder at the closest approach)' },
      font: FONT,
      margin: { l: 0, r: 0, t: TOOLBAR_PX, b: 0 },
      legend: { x: 1, xanchor: 'right', y: 1, bgcolor: 'rgba(255,255,255,0.7)', font: { size: 11 } },
      scene: {
        aspectmode: 'manual',
        aspectratio: aspectRatio(traces),
        xaxis: { title: { text: 'x (m)' } }, yaxis: { title: { text: 'y (m)' } }, zaxis: { title: { text: 'z (m)' } },
        camera: { eye: { x: -0.85, y: -0.85, z: 0.55 } }
      }
    };
    return { kind: 'trajectory-3d', wide: true, traces: traces, layout: layout };
  }

  function planeXY(section) {
    var traces = [], shapes = [];
    section.runs.forEach(function (run, r) {
      var o = run.ownship;
      var dash = RUN_DASH[r % RUN_DASH.length];
      if (r === 0 && o.plan_x_m) {
        traces.push({
          type: 'scatter', mode: 'lines', name: o.id + ' plan', x: o.plan_x_m, y: o.plan_y_m, customdata: run.t,
          line: { color: '#222', width: 1.5, dash: 'dash' },
          hovertemplate: o.id + ' plan<br>t %{customdata:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m<extra></extra>'
        });
      }
      phaseSegments(run, o.x_m, o.y_m, null).forEach(function (s) {
        var name = runName(section, run, o.id + ' ' + s.phase);
        traces.push({
          type: 'scatter', mode: 'lines', name: name, x: s.points.x, y: s.points.y, customdata: s.points.t,
          line: { color: PHASE_COLORS[s.phase], width: 2.5, dash: dash }, legendgroup: 'phase-' + s.phase,
          hovertemplate: name + '<br>t %{customdata:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m<extra></extra>'
        });
      });
      run.intruders.forEach(function (b, i) {
        var name = runName(section, run, 'intruder ' + b.id);
        traces.push({
          type: 'scatter', mode: 'lines', name: name, x: b.x_m, y: b.y_m, customdata: run.t,
          line: { color: INTRUDER_COLORS[i % INTRUDER_COLORS.length], width: 2, dash: dash },
          hovertemplate: name + '<br>t %{customdata:.2f} s<br>x %{x:.1f} m<br>y %{y:.1f} m<extra></extra>'
        });
      });
      reportTraces(section, run, r, false).forEach(function (t) { traces.push(t); });
      var c = run.closest;
      if (c && c.intruder_m) {
        var label = runName(section, run, 'closest approach (t ' + fmt(c.t_s) + ' s)');
        traces.push({
          type: 'scatter', mode: 'markers+lines', name: label, x: [c.ownship_m[0], c.intruder_m[0]],
          y: [c.ownship_m[1], c.intruder_m[1]], line: { color: '#000', width: 1 },
          marker: { size: 7, color: ['#1f77b4', '#000'], symbol: ['circle', 'x'] },
          hovertemplate: label + '<br>x %{x:.1f} m<br>y %{y:.1f} m<extra></extra>'
        });
        var s = run.summary || {};
        if (r === 0 && isNum(s.alert_threshold_m)) shapes.push(circle(c.intruder_m, s.alert_threshold_m, ALERT_COLOR, 'dot'));
        if (r === 0 && isNum(s.r_safe_m)) shapes.push(circle(c.intruder_m, s.r_safe_m, R_SAFE_COLOR, 'solid'));
      }
    });
    var layout = baseLayout('x-y plane (circles: r_safe solid, A_t dotted, about the intruder at the closest approach)', 'x (m)', 'y (m)');
    layout.yaxis.scaleanchor = 'x';
    layout.yaxis.scaleratio = 1;
    // One scale on both axes shrinks the plot area rather than widening a range past the data.
    layout.xaxis.constrain = 'domain';
    layout.yaxis.constrain = 'domain';
    // Beside the plot, not below it: a legend below grows with the runs until it covers the x axis's title.
    layout.legend = { orientation: 'v', x: 1.02, xanchor: 'left', y: 1, yanchor: 'top', font: { size: 11 } };
    layout.margin.b = 50;
    // A tall picture (a long climb-free run heading north) gets a tall plot, up to twice the usual height, so that
    // the plot area keeps a readable width at one scale.
    var span = aspectRatio(traces);
    layout.height = Math.round(Math.min(860, Math.max(420, layout.margin.t + layout.margin.b + 380 * span.y / span.x)));
    layout.shapes = shapes;
    return { kind: 'plane-xy', traces: traces, layout: layout };
  }

  function distancePlot(section) {
    var traces = [], annotations = [], top = 0, highest = 0;
    section.runs.forEach(function (run, r) {
      var dash = RUN_DASH[r % RUN_DASH.length];
      run.intruders.forEach(function (b, i) {
        if (!b.distance_m) return;
        b.distance_m.forEach(function (d) { if (isNum(d)) highest = Math.max(highest, d); });
        var name = runName(section, run, 'distance to ' + b.id);
        traces.push({
          type: 'scatter', mode: 'lines', name: name, x: run.t, y: b.distance_m,
          line: { color: INTRUDER_COLORS[i % INTRUDER_COLORS.length], width: 2, dash: dash },
          hovertemplate: name + '<br>t %{x:.2f} s<br>%{y:.2f} m<extra></extra>'
        });
      });
      (run.minima || []).forEach(function (m) {
        var b = run.intruders[m.intruder];
        var name = runName(section, run, 'minimum to ' + b.id + ': ' + fmt(m.d_m) + ' m at ' + fmt(m.t_s) + ' s');
        traces.push({
          type: 'scatter', mode: 'markers', name: name, x: [m.t_s], y: [m.d_m],
          marker: { size: 10, symbol: 'x', color: '#000' },
          hovertemplate: name + '<extra></extra>'
        });
        // Placed where no other label is once drawn (separateLabels).
        annotations.push({ name: 'd_min label', x: m.t_s, y: m.d_m,
          text: (section.runs.length > 1 ? run.label + ' ' : '') + (run.intruders.length > 1 ? b.id + ' ' : '') + 'd_min ' + fmt(m.d_m) + ' m',
          showarrow: true, arrowhead: 2, arrowcolor: '#444', ax: 25, ay: -30, font: { size: 11 },
          bgcolor: 'rgba(255,255,255,0.8)' });
        top = Math.max(top, m.d_m);
      });
    });
    var first = section.runs[0], s = first.summary || {};
    var lines = [hline(first.t, s.alert_threshold_m, 'A_t = ' + fmt(s.alert_threshold_m) + ' m', ALERT_COLOR, 'dot'),
      hline(first.t, s.r_safe_m, 'r_safe = ' + fmt(s.r_safe_m) + ' m', R_SAFE_COLOR, 'dash')];
    lines.forEach(function (l) { if (l) traces.push(l); });
    // Long runs end kilometres away; the first view shows the encounter (double-click shows everything).
    var near = Math.max(6 * (isNum(s.alert_threshold_m) ? s.alert_threshold_m : 0), 3 * top);
    var zoomed = near > 0 && highest > 1.5 * near;
    var layout = baseLayout('Distance to each intruder' + (zoomed ? ' (zoomed on the encounter; double-click for all)' : ''),
      't (s)', 'distance (m)');
    if (zoomed) layout.yaxis.range = [0, near];
    layout.annotations = annotations;
    addPhaseShading(layout, section);
    layout.hovermode = 'x unified';
    return { kind: 'distance', traces: traces, layout: layout };
  }

  // A legend below a drawn plot gets a bottom margin of its own height beside the tick labels and the x axis's title
  // (whose room is kTickAndTitlePx), so it never covers them, however many rows it wraps to; the figure grows so
  // that the plot area keeps at least kPlotAreaPx.
  var kTickAndTitlePx = 62, kPlotAreaPx = 260;
  function fitLegend(div) {
    var layout = div.layout, legend = div.querySelector('.legend');
    if (!legend || !layout.legend || layout.legend.yref !== 'container') return Promise.resolve();
    var bottom = Math.ceil(legend.getBoundingClientRect().height + kTickAndTitlePx);
    var height = Math.max(div.getBoundingClientRect().height, layout.margin.t + kPlotAreaPx + bottom);
    return Plotly.relayout(div, { 'margin.b': bottom, height: Math.round(height) });
  }

  // The d_min labels of a drawn plot moved, one by one in time order, to the first offset (above the point, then
  // below) at which the label's box meets no label placed before it and stays inside the plot area.
  function separateLabels(div) {
    var full = div._fullLayout, anns = (div.layout && div.layout.annotations) || [];
    var xa = full.xaxis, ya = full.yaxis;
    var labels = [];
    anns.forEach(function (a, i) {
      if (a.name !== 'd_min label') return;
      var node = div.querySelector('.annotation[data-index="' + i + '"] .annotation-text-g');
      if (!node) return;
      var box = node.getBoundingClientRect();
      labels.push({ i: i, w: box.width, h: box.height, px: xa._offset + xa.l2p(a.x), py: ya._offset + ya.l2p(a.y), ax: a.ax });
    });
    if (labels.length < 2) return Promise.resolve();
    labels.sort(function (a, b) { return a.px - b.px || a.i - b.i; });
    var offsets = [];
    for (var k = 0; k < 12; k++) offsets.push(-30 - 18 * k);
    for (k = 0; k < 12; k++) offsets.push(30 + 18 * k);
    var placed = [], update = {}, pad = 2;
    labels.forEach(function (l) {
      var chosen = offsets[0], box = null;
      for (var j = 0; j < offsets.length; j++) {
        var cx = l.px + l.ax, cy = l.py + offsets[j];
        var b = { x0: cx - l.w / 2 - pad, x1: cx + l.w / 2 + pad, y0: cy - l.h / 2 - pad, y1: cy + l.h / 2 + pad };
        var inside = b.y0 >= ya._offset && b.y1 <= ya._offset + ya._length;
        var free = placed.every(function (p) { return b.x1 <= p.x0 || b.x0 >= p.x1 || b.y1 <= p.y0 || b.y0 >= p.y1; });
        if (inside && free) { chosen = offsets[j]; box = b; break; }
      }
      if (!box) box = { x0: l.px + l.ax - l.w / 2, x1: l.px + l.ax + l.w / 2, y0: l.py + chosen - l.h / 2, y1: l.py + chosen + l.h / 2 };
      placed.push(box);
      update['annotations[' + l.i + '].ay'] = chosen;
    });
    return Plotly.relayout(div, update);
  }

  // es-robust's estimate of each intruder's motion (tracks.json) against the truth, over the decisions.
  function trackPlot(section, kind, title, yTitle, estKey, trueKey, unit) {
    var traces = [];
    section.runs.forEach(function (run, r) {
      (run.tracks || []).forEach(function (b, i) {
        var color = section.runs.length > 1 ? RUN_COLORS[r % RUN_COLORS.length] : INTRUDER_COLORS[i % INTRUDER_COLORS.length];
        [[estKey, 'estimated', 'solid'], [trueKey, 'true', 'dot']].forEach(function (k) {
          var name = runName(section, run, b.id + ' ' + k[1]);
          traces.push({
            type: 'scatter', mode: 'lines', name: name, x: b.t_s, y: b[k[0]],
            line: { color: color, width: 2, dash: k[2] },
            hovertemplate: name + '<br>t %{x:.2f} s<br>%{y:.4f} ' + unit + '<extra></extra>'
          });
        });
      });
    });
    var layout = baseLayout(title, 't (s)', yTitle);
    addPhaseShading(layout, section);
    layout.hovermode = 'x unified';
    return { kind: kind, traces: traces, layout: layout };
  }

  // The tube es-robust predicted, at each decision, for the intruder's closest approach: its radius against the
  // distance from the predicted to the true position there (inside while the error stays below the radius).
  function tubePlot(section) {
    var traces = [];
    section.runs.forEach(function (run, r) {
      (run.tracks || []).forEach(function (b, i) {
        var color = section.runs.length > 1 ? RUN_COLORS[r % RUN_COLORS.length] : INTRUDER_COLORS[i % INTRUDER_COLORS.length];
        var radius = runName(section, run, b.id + ' tube radius at its closest approach (t ' + fmt(b.t_cpa_s) + ' s)');
        var error = runName(section, run, b.id + ' predicted - true position there');
        traces.push({ type: 'scatter', mode: 'lines', name: radius, x: b.t_s, y: b.cpa_tube_radius_m,
          line: { color: color, width: 2 }, hovertemplate: radius + '<br>t %{x:.2f} s<br>%{y:.2f} m<extra></extra>' });
        traces.push({ type: 'scatter', mode: 'lines+markers', name: error, x: b.t_s, y: b.cpa_error_m,
          line: { color: color, width: 1, dash: 'dot' }, marker: { size: 4 },
          hovertemplate: error + '<br>t %{x:.2f} s<br>%{y:.2f} m<extra></extra>' });
      });
    });
    var layout = baseLayout('Predicted tube at the closest approach: radius against the true position\'s distance from the prediction',
      'decision time t (s)', 'm');
    layout.hovermode = 'x unified';
    return { kind: 'tube', traces: traces, layout: layout };
  }

  // Requested and applied commands of one angle against time, the flown angle, and the command limits.
  function commandPlot(section, kind, title, requestedKey, appliedKey, flownKey, upperKey, lowerKey, what) {
    var traces = [];
    section.runs.forEach(function (run, r) {
      var o = run.ownship;
      var color = RUN_COLORS[r % RUN_COLORS.length];
      var series = [[requestedKey, 'requested', 'dot', 1.5, 0.9], [appliedKey, 'applied', 'solid', 2, 1],
        [flownKey, 'flown', 'solid', 1, 0.45]];
      series.forEach(function (sr) {
        if (!o[sr[0]]) return;
        var name = runName(section, run, what + ' ' + sr[1]);
        traces.push({
          type: 'scatter', mode: 'lines', name: name, x: run.t, y: o[sr[0]], opacity: sr[4],
          line: { color: sr[1] === 'requested' && section.runs.length === 1 ? REQUESTED_COLOR : color, width: sr[3], dash: sr[2],
            shape: sr[1] === 'flown' ? 'linear' : 'hv' },
          hovertemplate: name + '<br>t %{x:.2f} s<br>%{y:.2f} deg<extra></extra>'
        });
      });
    });
    var first = section.runs[0];
    var upper = limitValue(first, upperKey), lower = limitValue(first, lowerKey);
    var l1 = hline(first.t, upper, 'limit ' + fmt(upper) + ' deg', LIMIT_COLOR, 'dash', 'limit-' + kind);
    var l2 = hline(first.t, isNum(lower) ? -lower : null, 'limit ' + fmt(isNum(lower) ? -lower : null) + ' deg', LIMIT_COLOR, 'dash', 'limit-' + kind);
    if (l1) traces.push(l1);
    if (l2) traces.push(l2);
    var layout = baseLayout(title, 't (s)', what + ' (deg)');
    addPhaseShading(layout, section);
    return { kind: kind, traces: traces, layout: layout };
  }

  function attitudePlot(section) {
    var traces = [];
    section.runs.forEach(function (run, r) {
      var o = run.ownship;
      var dash = RUN_DASH[r % RUN_DASH.length];
      if (o.heading_deg) {
        var h = breakWraps(run.t, o.heading_deg);
        var hn = runName(section, run, o.id + ' heading');
        traces.push({
          type: 'scatter', mode: 'lines', name: hn, x: h.x, y: h.y, line: { color: RUN_COLORS[r % RUN_COLORS.length], width: 2, dash: dash },
          hovertemplate: hn + '<br>t %{x:.2f} s<br>%{y:.2f} deg<extra></extra>'
        });
      }
      if (o.elevation_deg) {
        var en = runName(section, run, o.id + ' elevation');
        traces.push({
          type: 'scatter', mode: 'lines', name: en, x: run.t, y: o.elevation_deg, yaxis: 'y2',
          line: { color: RUN_COLORS[r % RUN_COLORS.length], width: 2, dash: dash },
          hovertemplate: en + '<br>t %{x:.2f} s<br>%{y:.2f} deg<extra></extra>'
        });
      }
    });
    var layout = baseLayout('Heading and elevation of the ownship', 't (s)', 'heading (deg)');
    layout.yaxis.range = [-180, 180];
    layout.yaxis.dtick = 90;
    layout.yaxis.domain = [0.42, 1];
    layout.yaxis2 = { title: { text: 'elevation (deg)' }, domain: [0, 0.34], zeroline: false };
    layout.xaxis.anchor = 'y2';
    addPhaseShading(layout, section);
    return { kind: 'attitude', traces: traces, layout: layout };
  }

  // ---------------------------------------------------------------- tables

  function table(headers, rows, numericColumns) {
    var head = el('tr', null, headers.map(function (h) { return el('th', { text: h }); }));
    var body = rows.map(function (row) {
      return el('tr', null, row.map(function (cell, i) {
        var attrs = typeof cell === 'object' && cell !== null && !Array.isArray(cell) ? cell : { text: cell };
        var td = el('td', { text: attrs.text === undefined ? '' : attrs.text });
        var cls = [];
        if (numericColumns && numericColumns.indexOf(i) >= 0) cls.push('num');
        if (attrs.cls) cls.push(attrs.cls);
        if (cls.length) td.className = cls.join(' ');
        if (attrs.node) { td.textContent = ''; td.appendChild(attrs.node); }
        return td;
      }));
    });
    return el('table', null, [el('thead', null, [head]), el('tbody', null, body)]);
  }

  // Each figure under its summary.json field (a '.' reaches into an object), so the page and the file say the same.
  var SUMMARY_KEYS = [
    ['d_min_m', 'minimum distance d_min'], ['d_min_minus_r_safe_m', 'd_min - r_safe'], ['t_d_min_s', 'time of d_min'],
    ['d_min_intruder', 'closest intruder'], ['loss_of_separation', 'loss of separation'],
    ['flight.first_alert_s', 'first alert'],
    ['r_safe_m', 'safety radius r_safe'], ['c_r', 'c_r'], ['alert_threshold_m', 'alert threshold A_t'],
    ['no_avoidance_d_min_m', 'd_min without avoidance'], ['no_avoidance_t_d_min_s', 'its time'],
    ['bank_cmd_requested_max_deg', 'max |bank command| requested'], ['bank_cmd_applied_max_deg', 'max |bank command| applied'],
    ['elevation_cmd_requested_max_deg', 'max |elevation command| requested'],
    ['elevation_cmd_applied_max_deg', 'max |elevation command| applied'],
    ['turn_rate_requested_max_deg_s', 'max |turn rate| requested'], ['turn_rate_applied_max_deg_s', 'max |turn rate| applied'],
    ['commands_within_limits', 'applied commands within limits *'],
    ['requested:bank_cmd', 'decisions requesting |bank| > bank_max', 'bank_max_deg'],
    ['requested:elevation_cmd', 'decisions requesting elevation > climb_max or < -dive_max', 'climb_max_deg'],
    ['requested:turn_rate_cmd', 'decisions requesting |turn rate| > turn_rate_max', 'turn_rate_max_deg_s'],
    ['max_path_deviation_m', 'max path deviation \u2020'],
    ['max_plan_offset_m', 'max plan offset \u2020'],
    ['speed_min_mps', 'min speed'], ['speed_max_mps', 'max speed'], ['decisions', 'decisions'],
    ['duration_s', 'duration'], ['dt_s', 'dt'], ['t_sam_s', 't_sam'], ['seed', 'seed'], ['strategy_provenance', 'provenance']
  ];

  function summaryValue(run, key) {
    var value = run.summary;
    key.split('.').forEach(function (part) { value = value && typeof value === 'object' ? value[part] : undefined; });
    return value;
  }

  // The requests beyond a limit, counted by the page's data at the decisions: "20 of 100".
  function requestedCell(run, what) {
    var counts = run.requested_beyond_limits;
    if (!counts || !counts.decisions) return { text: '\u2013' };
    return { text: counts[what] + ' of ' + counts.decisions, cls: counts[what] > 0 ? 'warn' : '' };
  }

  // The limit of a row when every run has the same one: " (45 deg)".
  function commonLimit(runs, key) {
    var values = runs.map(function (r) { return limitValue(r, key); });
    return values.every(function (v) { return isNum(v) && v === values[0]; }) ? ' (' + fmt(values[0]) + ' ' + unitOf(key) + ')' : '';
  }

  function summaryTable(section) {
    var runs = section.runs;
    var headers = ['figure'].concat(runs.map(function (r) { return r.label; })).concat(['unit', 'summary.json field']);
    var rows = [];
    SUMMARY_KEYS.forEach(function (kv) {
      var key = kv[0];
      var requested = key.indexOf('requested:') === 0 ? key.slice('requested:'.length) : null;
      if (requested ? !runs.some(function (r) { return r.requested_beyond_limits; })
        : !runs.some(function (r) { return summaryValue(r, key) !== undefined; })) return;
      var row = [{ text: requested && requested !== 'elevation_cmd' ? kv[1] + commonLimit(runs, kv[2]) : kv[1], cls: 'figure' }];
      runs.forEach(function (r) {
        if (requested) { row.push(requestedCell(r, requested)); return; }
        var v = summaryValue(r, key);
        var cell = { text: fmt(v) };
        if (key === 'loss_of_separation') cell.cls = v ? 'bad' : 'good';
        if (key === 'commands_within_limits') cell.cls = v ? 'good' : 'bad';
        row.push(cell);
      });
      row.push({ text: requested ? '' : unitOf(key), cls: 'unit' });
      row.push({ text: requested ? '(from trace.csv)' : key, cls: 'field' });
      rows.push(row);
    });
    var numeric = runs.map(function (_, i) { return i + 1; });
    return el('div', null, [table(headers, rows, numeric),
      el('p', { className: 'note', text: '* commands_within_limits: every applied (clipped) command and every flown rate ' +
        'stayed inside the limits; what the strategy requested may exceed them, and the rows below count the decisions ' +
        'that did (from trace.csv).' }),
      el('p', { className: 'note', text: '\u2020 Two distances from the plan: max_path_deviation_m from the plan as the strategy ' +
        're-times it (where the plan says the UAV should be now), max_plan_offset_m from the plan\'s path, timing ignored ' +
        '(the "plan offset" of paper.md and of sweeps).' })]);
  }

  function episodesTable(run) {
    var eps = (run.summary && run.summary.episodes) || [];
    if (!eps.length) return el('p', { className: 'note', text: run.label + ': no avoidance episode.' });
    var rows = eps.map(function (e, i) {
      var modes = e.modes ? Object.keys(e.modes).filter(function (m) { return e.modes[m] > 0; })
        .map(function (m) { return m + ' ' + e.modes[m]; }).join(', ') : '';
      return [String(i + 1), fmt(e.start_s), fmt(e.recovery_start_s), fmt(e.end_s), fmt(e.avoidance_duration_s),
        fmt(e.recovery_duration_s), fmt(e.d_min_m), fmt(e.t_d_min_s), modes];
    });
    return table(['episode', 'start (s)', 'recovery start (s)', 'end (s)', 'avoidance (s)', 'recovery (s)', 'd_min (m)',
      't_d_min (s)', 'decisions per mode'], rows, [1, 2, 3, 4, 5, 6, 7]);
  }

  function eventsTable(run) {
    var list = (run.events && run.events.list) || [];
    var rows = list.map(function (e) {
      return [fmt(e.t_s, 2), { node: el('span', { className: 'kind ' + e.kind, text: e.kind }) }, e.text];
    });
    var box = el('div', { className: 'events' }, [table(['t (s)', 'event', 'what'], rows, [0])]);
    if (run.events && run.events.omitted) {
      box.appendChild(el('p', { className: 'note', text: run.events.omitted + ' later events omitted (see trace.csv).' }));
    }
    return box;
  }

  function paperTable(paper) {
    var wrap = el('section', { className: 'paper', id: 'paper' }, [el('h2', { text: "The paper's cases: paper versus measured" })]);
    var keys = [['d_min_minus_r_safe_m', 'd_min - r_safe (m)'], ['t_d_min_s', 't_d_min (s)'],
      ['avoidance_duration_s', 'avoidance (s)'], ['recovery_duration_s', 'recovery (s)']];
    var headers = ['case'];
    keys.forEach(function (k) { headers.push(k[1] + ' paper', 'measured', 'diff'); });
    headers.push('loss of separation', 'within limits', 'no avoidance d_min - r_safe (m)');
    var rows = (paper.cases || []).map(function (c) {
      var p = c.paper || {}, m = c.measured || {};
      var row = [{ node: el('a', { href: '#case' + c['case'], text: String(c['case']) }) }];
      keys.forEach(function (k) {
        var pv = p[k[0]], mv = m[k[0]];
        row.push(fmt(pv), fmt(mv), isNum(pv) && isNum(mv) ? (mv - pv >= 0 ? '+' : '') + (mv - pv).toFixed(2) : '\u2013');
      });
      row.push({ text: fmt(m.loss_of_separation), cls: m.loss_of_separation ? 'bad' : 'good' },
        { text: fmt(m.commands_within_limits), cls: m.commands_within_limits ? 'good' : 'bad' },
        fmt(m.no_avoidance_d_min_minus_r_safe_m));
      return row;
    });
    var numeric = [];
    for (var i = 1; i <= 12; i++) numeric.push(i);
    numeric.push(15);
    wrap.appendChild(el('p', { className: 'note', text: 'Measured values are those of the first avoidance episode; diff = measured - paper.' }));
    wrap.appendChild(table(headers, rows, numeric));
    if ((paper.cases || []).some(function (c) { return c.whole_run && c.whole_run.length; })) {
      wrap.appendChild(robustTable(paper.cases));
    }
    if (paper.table8 && paper.table8.length) {
      wrap.appendChild(el('h3', { text: 'Table 8: case 2, d_min - r_safe for several r_safe and c_r' }));
      wrap.appendChild(table(['r_safe (m)', 'c_r', 'paper (m)', 'measured (m)', 'diff (m)'], paper.table8.map(function (r) {
        return [fmt(r.r_safe_m), fmt(r.c_r), fmt(r.paper_m), fmt(r.measured_m),
          isNum(r.measured_m) && isNum(r.paper_m) ? (r.measured_m - r.paper_m >= 0 ? '+' : '') + (r.measured_m - r.paper_m).toFixed(2) : '\u2013'];
      }), [0, 1, 2, 3, 4]));
    }
    return wrap;
  }

  // paper.md's "es-robust beside es on the seven cases (whole run)", from paper.json's whole_run of each case.
  function robustTable(cases) {
    var box = el('div', { id: 'paper-es-robust' }, [el('h3', { text: 'es-robust beside es on the cases (whole run)' }),
      el('p', { className: 'note', text: 'The paper\'s method (es) and ours (es-robust, docs/robust.md), each over the whole run: ' +
        'd_min - r_safe, when, the time off the plan and the largest offset from the plan\'s path (max_plan_offset_m).' })]);
    var keys = [['d_min_minus_r_safe_m', 'd_min - r_safe (m)', 1], ['t_d_min_s', 't_d_min (s)', 2],
      ['time_off_plan_s', 'off plan (s)', 1], ['max_plan_offset_m', 'plan offset (m)', 1]];
    var headers = ['case'];
    keys.forEach(function (k) { headers.push('es ' + k[1], 'es-robust'); });
    headers.push('es-robust loss of separation', 'es-robust within limits');
    var rows = cases.filter(function (c) { return c.whole_run && c.whole_run.length; }).map(function (c) {
      var by = {};
      c.whole_run.forEach(function (w) { by[w.strategy] = w; });
      var e = by.es || {}, r = by['es-robust'] || {};
      var row = [{ node: el('a', { href: '#case' + c['case'], text: String(c['case']) }) }];
      keys.forEach(function (k) { row.push(fmt(e[k[0]], k[2]), fmt(r[k[0]], k[2])); });
      row.push({ text: fmt(r.loss_of_separation), cls: r.loss_of_separation ? 'bad' : 'good' },
        { text: fmt(r.commands_within_limits), cls: r.commands_within_limits ? 'good' : 'bad' });
      return row;
    });
    box.appendChild(table(headers, rows, [1, 2, 3, 4, 5, 6, 7, 8]));
    return box;
  }

  // ---------------------------------------------------------------- deconflict degrade

  function pctText(r) {
    if (!r || !isNum(r.rate)) return '\u2013';
    return (100 * r.rate).toFixed(2) + ' % [' + (100 * r.wilson95[0]).toFixed(2) + ', ' + (100 * r.wilson95[1]).toFixed(2) + ']';
  }

  function degradeSection(d) {
    var wrap = el('section', { className: 'paper', id: 'degrade' }, [el('h2', { text: 'Loss of separation as the world gets harder' })]);
    wrap.appendChild(el('p', { className: 'note', text: 'Model ' + d.model_file + ', seed ' + d.seed + ', ' + d.encounters +
      ' encounters per level, the same at every level. Loss of separation: d_min < r_safe on the true states; bars and brackets: 95 % Wilson intervals.' }));
    var names = d.levels.map(function (l) { return l.name; });
    function cell(level, strategy) {
      return (d.results || []).filter(function (r) { return r.level === level && r.strategy === strategy; })[0];
    }
    var rows = d.strategies.map(function (s) {
      return [s].concat(names.map(function (n) { return pctText((cell(n, s) || {}).loss_of_separation); }));
    });
    wrap.appendChild(table(['strategy'].concat(names), rows, names.map(function (_, i) { return i + 1; })));
    var levelRows = d.levels.map(function (l) {
      var s = l.sensing, w = l.wind;
      var wind = (w.speed_mps || w.gust_sigma_h_mps || w.gust_sigma_v_mps)
        ? fmt(w.speed_mps, 1) + ' m/s, gusts ' + fmt(w.gust_sigma_h_mps) + ' / ' + fmt(w.gust_sigma_v_mps) + ' m/s, tau ' + fmt(w.gust_correlation_s) + ' s'
        : 'none';
      return [l.name, s.preset, fmt(s.position_sigma_h_m, 1) + ' / ' + fmt(s.position_sigma_v_m, 1), fmt(s.velocity_sigma_h_mps) + ' / ' + fmt(s.velocity_sigma_v_mps),
        fmt(s.latency_s), s.update_period_s ? fmt(s.update_period_s) : 't_sam', fmt(s.dropout_probability, 3),
        s.detection_range_m ? fmt(s.detection_range_m, 0) : 'unlimited', wind, fmt(l.limits.t_phi_s), fmt(l.limits.t_theta_s)];
    });
    wrap.appendChild(el('h3', { text: 'Levels' }));
    wrap.appendChild(table(['level', 'sensing', 'position sigma h / v (m)', 'velocity sigma h / v (m/s)', 'latency (s)', 'update (s)',
      'dropout probability', 'detection range (m)', 'wind', 'T_phi (s)', 'T_theta (s)'], levelRows, [2, 3, 4, 5, 6, 7, 9, 10]));
    var traces = d.strategies.map(function (s, k) {
      var cs = names.map(function (n) { return (cell(n, s) || {}).loss_of_separation || {}; });
      var y = cs.map(function (c) { return isNum(c.rate) ? 100 * c.rate : null; });
      return {
        type: 'scatter', mode: 'lines+markers', name: s, x: names, y: y,
        line: { color: RUN_COLORS[k % RUN_COLORS.length], width: 2 }, marker: { size: 8 },
        error_y: { type: 'data', symmetric: false, visible: true,
          array: cs.map(function (c, i) { return isNum(c.rate) ? 100 * c.wilson95[1] - y[i] : null; }),
          arrayminus: cs.map(function (c, i) { return isNum(c.rate) ? y[i] - 100 * c.wilson95[0] : null; }) },
        hovertemplate: s + '<br>%{x}<br>%{y:.2f} %<extra></extra>'
      };
    });
    var layout = baseLayout('Loss-of-separation rate against the level (95 % Wilson intervals)', 'level', 'loss of separation (%)');
    layout.xaxis.type = 'category';
    layout.yaxis.rangemode = 'tozero';
    layout.margin.l = 60;
    wrap.appendChild(el('div', { className: 'plots' }, [plotBox('degrade-plot', { kind: 'degrade', wide: true, traces: traces, layout: layout })]));
    return wrap;
  }

  // ---------------------------------------------------------------- deconflict compare

  // A parameter as it is: a flag true / false, a count an integer, a double with its digits.
  function parameterText(v) {
    if (typeof v === 'boolean') return v ? 'true' : 'false';
    if (typeof v !== 'number') return v === null || v === undefined ? '\u2013' : String(v);
    return Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(6)));
  }

  function compareSection(c) {
    var wrap = el('section', { className: 'paper', id: 'compare' }, [el('h2', { text: 'Case 7, the speed grid and CPU per decision' })]);
    wrap.appendChild(el('p', { className: 'note', text: 'Command: ' + c.command + '. Scenario ' + c.scenario + ', r_safe ' + fmt(c.r_safe_m) +
      ' m, turn-rate limit ' + fmt(c.turn_rate_limit_deg_s) + ' deg/s, back on the plan within ' + fmt(c.return_tolerance_m) +
      ' m. Provenance: published (a published algorithm in our code), reconstructed (our derivation), ours.' }));
    var rows = (c.case7 || []).map(function (r) {
      return [r.strategy, r.provenance, fmt(r.d_min_minus_r_safe_m, 1), fmt(r.avoidance_duration_s, 0),
        { text: fmt(r.returned_to_plan), cls: r.returned_to_plan ? 'good' : 'bad' }, fmt(r.return_time_s, 1),
        fmt(r.max_turn_rate_deg_s, 1) + ' / ' + fmt(r.max_turn_rate_flown_deg_s, 1),
        fmt(r.speed_min_mps, 1) + '\u2013' + fmt(r.speed_max_mps, 1), fmt(r.max_path_deviation_m, 0), String(r.episodes),
        { text: fmt(r.commands_within_limits), cls: r.commands_within_limits ? 'good' : 'bad' }];
    });
    wrap.appendChild(el('h3', { text: 'Case 7' }));
    wrap.appendChild(table(['strategy', 'provenance', 'd_min - r_safe (m)', 'avoidance (s)', 'returned to plan', 'return time (s)',
      'max turn rate requested in avoidance / flown (deg/s)', 'speed (m/s)', 'max path deviation (m)', 'episodes',
      'applied commands within limits'], rows, [2, 3, 5, 6, 7, 8, 9]));
    var boxes = [];
    var bars = { type: 'bar', name: 'd_min - r_safe', x: (c.case7 || []).map(function (r) { return r.strategy; }),
      y: (c.case7 || []).map(function (r) { return r.d_min_minus_r_safe_m; }),
      marker: { color: (c.case7 || []).map(function (r) { return r.d_min_minus_r_safe_m < 0 ? R_SAFE_COLOR : RUN_COLORS[0]; }) },
      hovertemplate: '%{x}: %{y:.1f} m<extra></extra>' };
    var barLayout = baseLayout('Case 7: d_min - r_safe per strategy (below 0: inside r_safe)', 'strategy', 'd_min - r_safe (m)');
    barLayout.xaxis.type = 'category';
    barLayout.showlegend = false;
    boxes.push(plotBox('compare-case7', { kind: 'compare-case7', traces: [bars], layout: barLayout }));

    // The grid: one heat map per strategy on one colour scale that breaks at r_safe (reds below it, blues above), so
    // a cell a metre inside r_safe never looks like one a metre outside; those below are also starred.
    var grid = c.grid || { cells: [], speeds_mps: [] }, speeds = grid.speeds_mps || [];
    var all = grid.cells.map(function (cell) { return cell.d_min_m; });
    var zmin = Math.min.apply(null, all.concat([c.r_safe_m])), zmax = Math.max.apply(null, all.concat([c.r_safe_m + 1]));
    var at = (c.r_safe_m - zmin) / (zmax - zmin);
    var scale = at > 0 ? [[0, '#b2182b'], [at, '#f4a582'], [at, '#d1e5f0'], [1, '#2166ac']] : [[0, '#d1e5f0'], [1, '#2166ac']];
    (grid.below_r_safe || []).forEach(function (b) {
      var z = speeds.map(function (vb) {
        return speeds.map(function (va) {
          var hit = grid.cells.filter(function (cell) { return cell.strategy === b.strategy && cell.speed_a_mps === va && cell.speed_b_mps === vb; })[0];
          return hit ? hit.d_min_m : null;
        });
      });
      var text = z.map(function (row) { return row.map(function (d) { return isNum(d) ? (d < c.r_safe_m ? '*' : '') + d.toFixed(1) : ''; }); });
      var trace = { type: 'heatmap', name: b.strategy, x: speeds, y: speeds, z: z, text: text, texttemplate: '%{text}',
        zmin: zmin, zmax: zmax, colorscale: scale, colorbar: { title: { text: 'd_min (m)' } },
        hovertemplate: b.strategy + '<br>UAV(a) %{x} m/s, UAV(b) %{y} m/s<br>d_min %{z:.1f} m<extra></extra>' };
      var layout = baseLayout(b.strategy + ' (' + b.provenance + '): ' + b.count + ' of ' + (speeds.length * speeds.length) +
        ' cells below r_safe (starred); d_min (m)', 'UAV(a) speed (m/s)', 'UAV(b) speed (m/s)');
      layout.xaxis.type = 'category';
      layout.yaxis.type = 'category';
      layout.margin.b = 60;
      boxes.push(plotBox('compare-grid-' + slug(b.strategy), { kind: 'compare-grid', traces: [trace], layout: layout }));
    });
    if (c.cpu && c.cpu.length) {
      var cpuLayout = baseLayout('CPU per decision on this machine (C++), ns', 'strategy', 'ns per decision');
      cpuLayout.xaxis.type = 'category';
      cpuLayout.showlegend = false;
      boxes.push(plotBox('compare-cpu', { kind: 'compare-cpu', layout: cpuLayout, traces: [{ type: 'bar', x: c.cpu.map(function (r) { return r.strategy; }),
        y: c.cpu.map(function (r) { return r.ns_per_decision; }), marker: { color: RUN_COLORS[1] }, hovertemplate: '%{x}: %{y:.0f} ns<extra></extra>' }] }));
    }
    wrap.appendChild(el('h3', { text: 'The speed grid (Tables 9-11)' }));
    wrap.appendChild(el('p', { className: 'note', text: grid.construction ? 'Each cell: ' + grid.construction + '.' +
      (grid.no_avoidance_d_min_m ? ' Without avoidance (none), d_min over the grid ranges ' + fmt(grid.no_avoidance_d_min_m.min, 1) + '\u2013' +
        fmt(grid.no_avoidance_d_min_m.max, 1) + ' m.' : '') : '' }));
    wrap.appendChild(el('div', { className: 'plots' }, boxes));
    wrap.appendChild(el('h3', { text: 'CPU per decision (Table 12)' }));
    if (c.cpu && c.cpu.length) {
      wrap.appendChild(table(['strategy', 'provenance', 'benchmark', 'ns per decision (this machine, C++)', 'iterations', 'paper (MATLAB, us)'],
        c.cpu.map(function (r) { return [r.strategy, r.provenance, r.benchmark, fmt(r.ns_per_decision, 0), fmt(r.iterations), fmt(r.paper_matlab_us, 1)]; }),
        [3, 4, 5]));
      wrap.appendChild(el('p', { className: 'note', text: String(c.cpu_context) + '. The paper\'s figures come from MATLAB on another machine: compare the ordering, not the ratio.' }));
    } else {
      wrap.appendChild(el('p', { className: 'note', text: 'Not measured (--no-cpu).' }));
    }
    wrap.appendChild(el('h3', { text: 'Parameters' }));
    var prow = [];
    (c.case7 || []).map(function (r) { return r.strategy; }).forEach(function (name) {
      var params = (c.parameters || {})[name];
      if (!params) return;
      var keys = Object.keys(params);
      if (!keys.length) prow.push([name, '(the scenario\'s avoidance block: r_safe, c_r, mode, after_avoidance)', '']);
      keys.forEach(function (k) { prow.push([name, k, parameterText(params[k])]); });
    });
    wrap.appendChild(el('div', { className: 'events compare-parameters' }, [table(['strategy', 'parameter', 'value'], prow, [2])]));
    return wrap;
  }

  // ---------------------------------------------------------------- the page

  function sectionId(section, index) {
    var m = /case\s*(\d+)/i.exec(section.scenario);
    return m ? 'case' + m[1] : 'scenario-' + (index + 1) + '-' + slug(section.scenario);
  }

  var pending = [];

  // The run as web/snapshot.js takes it: times, every UAV's positions, the safety sphere about each intruder and
  // what the strategy saw (reports.csv). It opens at the closest approach.
  function snapshotModel(run) {
    var s = run.summary || {};
    var aircraft = [{ id: run.ownship.id, color: RUN_COLORS[0], x: run.ownship.x_m, y: run.ownship.y_m, z: run.ownship.z_m }];
    run.intruders.forEach(function (b, i) {
      aircraft.push({ id: b.id, color: INTRUDER_COLORS[i % INTRUDER_COLORS.length], x: b.x_m, y: b.y_m, z: b.z_m });
    });
    var start = 0;
    if (run.closest) {
      run.t.forEach(function (t, k) { if (Math.abs(t - run.closest.t_s) < Math.abs(run.t[start] - run.closest.t_s)) start = k; });
    }
    return {
      t: run.t, aircraft: aircraft, reference: 0, protect: run.intruders.map(function (_, i) { return i + 1; }),
      r_safe_m: s.r_safe_m, alert_m: s.alert_threshold_m, start: start, trail_s: 20,
      reports: (run.reports || []).filter(function (rep) { return rep.t && rep.t.length; }).map(function (rep) {
        return { of: rep.uav, t: rep.t, x: rep.x_m, y: rep.y_m, z: rep.z_m,
          age_s: rep.t.map(function (t, k) { return isNum(rep.report_time_s[k]) ? t - rep.report_time_s[k] : null; }) };
      })
    };
  }

  // Every UAV at one instant, with a time slider (web/snapshot.js); one run at a time when several overlay.
  function snapshotBox(section, id) {
    var box = el('figure', { className: 'plot-box wide snapshot', id: id + '-snapshot' }, [el('figcaption', { className: 'plot-title',
      text: 'At one instant: every UAV, its trail of 20 s, the r_safe sphere about each intruder (dotted: its outline from above; ' +
        'solid: cut at the ownship\'s altitude, so the ownship is inside the sphere exactly when inside that circle)' +
        (section.runs.some(function (r) { return r.reports; }) ? ' and what the strategy last saw (crosses)' : '') })]);
    var holder = el('div', { className: 'snapshot-holder' });
    var choice = null;
    if (section.runs.length > 1) {
      choice = el('select', { className: 'snapshot-run', 'aria-label': 'run' }, section.runs.map(function (r, i) {
        return el('option', { value: String(i), text: r.label });
      }));
      box.appendChild(el('label', { className: 'note snapshot-choice', text: 'run ' }, [choice]));
    }
    box.appendChild(holder);
    pending.push({ draw: function () {
      function make(r) {
        holder.textContent = '';
        var view = DeconflictSnapshot.create(holder, snapshotModel(section.runs[r]));
        status.snapshots[id] = view;
        return view.drawn();
      }
      if (choice) choice.addEventListener('change', function () { make(Number(choice.value)); });
      return make(0);
    } });
    return box;
  }

  // ---- alert levels and bands (issue 19) ----------------------------------------------------------------------
  var ALERT_LEVEL_NAMES = ['none', 'preventive', 'corrective', 'warning'];
  var ALERT_LEVEL_COLORS = ['#d9d9d9', '#ffd84d', '#f4a100', '#b2182b'];
  var REGION_COLORS = { none: '#d9f0d3', far: '#ffd84d', mid: '#f4a100', near: '#b2182b', recovery: '#1a9850' };
  var REGION_ORDER = ['none', 'far', 'mid', 'near', 'recovery'];

  // The overall alert level over time (trace.csv's alert_level), one strip per run: a thick line per interval in its
  // level's colour, from the intervals page_data.cpp found in the full-resolution trace.
  function alertStrip(section) {
    var traces = [], labels = [];
    section.runs.forEach(function (run) {
      var label = section.runs.length > 1 ? run.label : 'overall';
      labels.push(label);
      ALERT_LEVEL_NAMES.forEach(function (name, level) {
        var xs = [], ys = [];
        (run.alert_levels || []).forEach(function (iv) {
          if (iv.level !== level) return;
          xs.push(iv.start_s, iv.end_s, null);
          ys.push(label, label, null);
        });
        if (!xs.length) return;
        traces.push({ type: 'scatter', mode: 'lines', name: runName(section, run, 'alert level ' + level + ' ' + name), x: xs, y: ys,
          line: { color: ALERT_LEVEL_COLORS[level], width: 22 }, legendgroup: 'level ' + level,
          hovertemplate: 'alert level ' + level + ' (' + name + ')<br>t %{x:.2f} s<extra></extra>' });
      });
    });
    var layout = baseLayout('Alert level over time (trace.csv alert_level: 0 none, 1 preventive, 2 corrective, 3 warning)',
      't (s)', '');
    layout.yaxis = { type: 'category', categoryarray: labels, automargin: true, fixedrange: true };
    layout.height = 150 + 40 * labels.length;
    return { kind: 'alert-level', traces: traces, layout: layout, wide: true };
  }

  // The decision in force at time t: the last bands sample at or before it (the first before the first decision).
  function bandsIndexAt(bands, t) {
    var j = 0;
    for (var k = 0; k < bands.t.length; ++k) if (bands.t[k] <= t + 1e-9) j = k;
    return j;
  }

  // A track compass (polar, 0 deg along +x, counter-clockwise: the heading convention) and a vertical-speed tape,
  // each band drawn in its region's colour, with the ownship's track and vertical speed at the decision.
  function bandsFigure(run, j) {
    var b = run.bands, traces = [];
    REGION_ORDER.forEach(function (region) {
      var theta = [], width = [];
      b.horizontal_direction_deg[j].forEach(function (band) {
        if (band[2] !== region) return;
        theta.push((band[0] + band[1]) / 2);
        width.push(band[1] - band[0]);
      });
      if (theta.length) {
        traces.push({ type: 'barpolar', name: 'track ' + region, theta: theta, width: width, r: theta.map(function () { return 1; }),
          base: theta.map(function () { return 0.55; }), marker: { color: REGION_COLORS[region], line: { width: 0 } },
          hovertemplate: 'track ' + region + '<extra></extra>', subplot: 'polar' });
      }
      var xs = [], base = [], height = [];
      b.vertical_speed_mps[j].forEach(function (band) {
        if (band[2] !== region) return;
        xs.push(0);
        base.push(band[0]);
        height.push(band[1] - band[0]);
      });
      if (xs.length) {
        traces.push({ type: 'bar', name: 'vertical speed ' + region, x: xs, y: height, base: base, width: 0.8,
          marker: { color: REGION_COLORS[region], line: { width: 0 } }, xaxis: 'x', yaxis: 'y',
          hovertemplate: 'vertical speed ' + region + ': %{base:.2f} to %{y:.2f} m/s<extra></extra>' });
      }
    });
    var track = b.track_deg[j], vz = b.vertical_speed_now_mps[j];
    traces.push({ type: 'scatterpolar', name: 'ownship track ' + fmt(track, 1) + ' deg', theta: [track, track], r: [0, 1.6],
      mode: 'lines', line: { color: '#000', width: 3 }, subplot: 'polar', hoverinfo: 'name' });
    traces.push({ type: 'scatter', name: 'ownship vertical speed ' + fmt(vz, 2) + ' m/s', x: [-0.5, 0.5], y: [vz, vz], mode: 'lines',
      line: { color: '#000', width: 3 }, xaxis: 'x', yaxis: 'y', hoverinfo: 'name' });
    var layout = {
      font: FONT, showlegend: false, margin: { l: 60, r: 20, t: TOOLBAR_PX, b: 30 }, height: 360, barmode: 'overlay',
      polar: { domain: { x: [0, 0.62], y: [0, 1] }, radialaxis: { visible: false, range: [0, 1.6] },
        angularaxis: { rotation: 0, direction: 'counterclockwise', dtick: 30 } },
      xaxis: { domain: [0.75, 1], range: [-0.6, 0.6], showticklabels: false, fixedrange: true, zeroline: false },
      yaxis: { title: { text: 'vertical speed (m/s)' }, zeroline: true, fixedrange: true },
      annotations: [{ xref: 'paper', yref: 'paper', x: 0, y: 1.02, showarrow: false, xanchor: 'left',
        text: 'decision t = ' + fmt(b.t[j], 2) + ' s (' + b.manoeuvre + ')' }]
    };
    return { traces: traces, layout: layout };
  }

  // The bands of the run shown in the snapshot view, at the snapshot's instant: it follows the view's data-t
  // attribute, which the time slider, the play button and the run choice all set.
  function bandsBox(section, id) {
    if (!section.runs.some(function (r) { return r.bands && r.bands.t.length; })) return null;
    var box = el('figure', { className: 'plot-box wide bands', id: id + '-bands' }, [el('figcaption', { className: 'plot-title',
      text: 'Bands at the snapshot\'s instant (bands.csv), as DAIDALUS draws them: the track compass (0 deg along +x, ' +
        'counter-clockwise) and the vertical-speed tape; none light green, far yellow, mid orange, near red, recovery green; ' +
        'black: the ownship\'s track and vertical speed' })]);
    var div = el('div', { className: 'plot', id: id + '-bands-plot', 'data-kind': 'bands' });
    box.appendChild(div);
    pending.push({ draw: function () {
      var holder = document.querySelector('#' + id + '-snapshot .snapshot-holder');
      var choice = document.querySelector('#' + id + '-snapshot .snapshot-run');
      var drawing = Promise.resolve();
      var view = { index: -1, t_s: null, run: -1, drawn: function () { return drawing; } };
      status.bands = status.bands || {};
      status.bands[id] = view;
      function draw() {
        var r = choice ? Number(choice.value) : 0, run = section.runs[r];
        var t = holder ? Number(holder.getAttribute('data-t')) : 0;
        if (!run.bands || !run.bands.t.length) { div.textContent = 'no bands.csv for ' + run.label; return drawing; }
        var j = bandsIndexAt(run.bands, isNum(t) ? t : 0);
        view.index = j; view.t_s = run.bands.t[j]; view.run = r;
        var fig = bandsFigure(run, j);
        drawing = drawing.then(function () { return Plotly.react(div, fig.traces, fig.layout, CONFIG); });
        return drawing;
      }
      if (holder) new MutationObserver(function () { draw(); }).observe(holder, { attributes: true, attributeFilter: ['data-t'] });
      return draw();
    } });
    return box;
  }

  // A plot and its title, as a caption above it; queued to be drawn.
  function plotBox(id, spec) {
    var title = spec.layout.title && spec.layout.title.text;
    delete spec.layout.title;
    var div = el('div', { className: 'plot', id: id, 'data-kind': spec.kind });
    var box = el('figure', { className: 'plot-box' + (spec.wide ? ' wide' : '') },
      [el('figcaption', { className: 'plot-title', text: title || '' }), div]);
    pending.push({ div: div, spec: spec });
    return box;
  }

  function addSection(main, section, index) {
    var id = sectionId(section, index);
    var node = el('section', { className: 'scenario', id: id });
    node.appendChild(el('h2', { text: section.scenario }));
    if (section.description) node.appendChild(el('p', { className: 'description', text: section.description }));
    var runInfo = section.runs.map(function (r) {
      return r.label + ': ' + r.dir + ' (' + r.samples + ' samples per UAV, ' + r.plotted_samples + ' plotted)';
    }).join('; ');
    node.appendChild(el('p', { className: 'note', text: runInfo }));
    var world = section.runs.map(function (r) {
      var s = r.summary || {}, parts = [];
      if (s.sensing) parts.push('sensing ' + s.sensing.preset + ' (dots: what the strategy saw; the lines are the truth)');
      if (s.wind) {
        var w = s.wind;
        parts.push('wind ' + fmt(w.speed_mps, 1) + ' m/s toward (' + w.velocity_mps.map(function (v) { return fmt(v, 1); }).join(', ') +
          ')' + (w.gust_sigma_h_mps || w.gust_sigma_v_mps ? ', gusts ' + fmt(w.gust_sigma_h_mps) + ' / ' + fmt(w.gust_sigma_v_mps) +
          ' m/s (h / v), tau ' + fmt(w.gust_correlation_s) + ' s' : ''));
      }
      return parts.length ? (section.runs.length > 1 ? r.label + ': ' : '') + parts.join('; ') : '';
    }).filter(function (t) { return t; });
    if (world.length) node.appendChild(el('p', { className: 'note world', text: 'World: ' + world.join(' | ') + '.' }));

    var left = el('div', { className: 'summary-box' }, [el('h3', { text: 'Summary' }), summaryTable(section)]);
    var right = el('div', null, [el('h3', { text: 'Events' })]);
    section.runs.forEach(function (r) {
      if (section.runs.length > 1) right.appendChild(el('h3', { text: r.label }));
      right.appendChild(eventsTable(r));
    });
    var episodes = el('div', null, [el('h3', { text: 'Avoidance episodes' })]);
    section.runs.forEach(function (r) {
      if (section.runs.length > 1) episodes.appendChild(el('p', { className: 'note', text: r.label }));
      episodes.appendChild(episodesTable(r));
    });
    node.appendChild(el('div', { className: 'tables' }, [left, right]));
    node.appendChild(episodes);

    var plots = el('div', { className: 'plots' });
    var specs = [
      trajectory3d(section), planeXY(section), distancePlot(section),
      commandPlot(section, 'bank', 'Bank command: requested, applied (clipped), flown; limits', 'bank_cmd_req_deg', 'bank_cmd_deg',
        'bank_deg', 'bank_max_deg', 'bank_max_deg', 'bank'),
      commandPlot(section, 'elevation-command', 'Elevation command: requested, applied (clipped), flown; limits',
        'elevation_cmd_req_deg', 'elevation_cmd_deg', 'elevation_deg', 'climb_max_deg', 'dive_max_deg', 'elevation'),
      attitudePlot(section)
    ];
    if (section.runs.some(function (r) { return r.tracks && r.tracks.length; })) {
      specs.push(trackPlot(section, 'turn-rate-estimate', 'es-robust: each intruder\'s turn rate, estimated (CT) and true',
        'turn rate (deg/s)', 'turn_rate_est_deg_s', 'turn_rate_true_deg_s', 'deg/s'));
      specs.push(trackPlot(section, 'acceleration-estimate', 'es-robust: each intruder\'s |acceleration|, estimated (CA) and true',
        '|a| (m/s^2)', 'acceleration_est_mps2', 'acceleration_true_mps2', 'm/s^2'));
      specs.push(tubePlot(section));
    }
    if (section.runs.some(function (r) { return r.alert_levels && r.alert_levels.length; })) specs.push(alertStrip(section));
    specs.forEach(function (spec) { plots.appendChild(plotBox(id + '-' + spec.kind, spec)); });
    node.appendChild(plots);
    node.appendChild(snapshotBox(section, id));
    var bands = bandsBox(section, id);
    if (bands) node.appendChild(bands);
    main.appendChild(node);
    return { id: id, name: section.scenario };
  }

  function build() {
    var main = document.getElementById('report');
    main.textContent = '';
    if (data.paper && data.paper.cases) main.appendChild(paperTable(data.paper));
    if (data.compare) {
      var cnote = document.querySelector('.legend-note');
      if (cnote) cnote.hidden = true;  // no flown path on this page
      main.appendChild(compareSection(data.compare));
    }
    if (data.degrade) {
      var note = document.querySelector('.legend-note');
      if (note) note.hidden = true;  // no flown path on this page
      main.appendChild(degradeSection(data.degrade));
    }
    var toc = document.getElementById('toc');
    var links = (data.sections || []).map(function (s, i) { return addSection(main, s, i); });
    if (links.length > 1 && toc) {
      links.forEach(function (l) { toc.appendChild(el('a', { href: '#' + l.id, text: l.name })); });
    }
    // One plot after another, yielding to the browser in between, so the page shows and scrolls while a long
    // paper report is still drawing.
    var chain = Promise.resolve();
    pending.forEach(function (p) {
      chain = chain.then(function () {
        return new Promise(function (resolve) { setTimeout(resolve, 0); });
      }).then(function () {
        var started = Date.now();
        if (p.draw) return p.draw().then(function () { status.plots += 1; });
        return Plotly.newPlot(p.div, p.spec.traces, p.spec.layout, CONFIG).then(function () {
          return fitLegend(p.div).then(function () { return p.spec.kind === 'distance' ? separateLabels(p.div) : null; });
        }).then(function () {
          status.plots += 1;
          status.traces += p.spec.traces.length;
          status.timings.push({ id: p.div.id, ms: Date.now() - started });
        });
      });
    });
    return chain;
  }

  DeconflictPage.run(build, status, showError);
})();

// deconflict report of a sweep or a degrade directory: draws the page from the JSON in #page-data (written by
// deconflict::report, sweep_page.cpp). Every rate, interval and percentile shown is summary.json's (or
// degrade.json's) as written; nothing here computes a statistic. Runs offline; Plotly is inlined above.
(function () {
  'use strict';

  var status = { ready: false, plots: 0, traces: 0, errors: [], kind: null };
  var showError = DeconflictPage.start(status);  // web/page.js

  var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#17becf', '#e377c2', '#7f7f7f', '#bcbd22'];
  var KIND_COLORS = { induced: '#d62728', resolved: '#2ca02c', both: '#ff7f0e', neither: '#9aa3ad' };
  var R_SAFE_COLOR = '#c0392b';
  var NMAC_COLOR = '#6a1b9a';
  var CONFIG = { responsive: true, displaylogo: false, scrollZoom: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
  // encounters::MotionType order (the object keys of the data need not keep it).
  var MOTIONS = ['none', 'constant_acceleration', 'paper', 'constant_turn', 'random_jerk'];
  var COST_LABELS = { path_deviation_m: 'path deviation (m)', plan_offset_m: 'plan offset (m)',
    time_off_plan_s: 'time off plan (s)', extra_distance_m: 'extra distance (m)' };

  var data = JSON.parse(document.getElementById('page-data').textContent);
  status.kind = data.kind;
  var pending = [];

  // ---------------------------------------------------------------- helpers

  var el = DeconflictPage.el, isNum = DeconflictPage.isNum, table = DeconflictPage.table;  // web/page.js
  var section = DeconflictPage.section, fmt = DeconflictPage.fmt, layout = DeconflictPage.layout;
  function pct(r) {
    if (!r || !isNum(r.rate)) return '\u2013';
    return (100 * r.rate).toFixed(2) + ' % [' + (100 * r.wilson95[0]).toFixed(2) + ', ' + (100 * r.wilson95[1]).toFixed(2) + ']';
  }
  function countPct(r) { return r ? r.count + ' (' + pct(r) + ')' : '\u2013'; }
  function ratioText(rr) {
    if (!rr || !isNum(rr.value)) return '\u2013';
    return fmt(rr.value, 4) + (rr.ci95 ? ' [' + fmt(rr.ci95[0], 4) + ', ' + fmt(rr.ci95[1], 4) + ']' : '');
  }
  function color(k) { return COLORS[k % COLORS.length]; }
  // Bars with their Wilson intervals as error bars, in percent.
  function rateBars(name, k, x, rates) {
    var y = rates.map(function (r) { return r && isNum(r.rate) ? 100 * r.rate : null; });
    return {
      type: 'bar', name: name, x: x, y: y, marker: { color: color(k) },
      error_y: { type: 'data', symmetric: false, visible: true, color: '#333', thickness: 1.2, width: 3,
        array: rates.map(function (r, i) { return y[i] === null ? null : 100 * r.wilson95[1] - y[i]; }),
        arrayminus: rates.map(function (r, i) { return y[i] === null ? null : y[i] - 100 * r.wilson95[0]; }) },
      hovertemplate: name + '<br>%{x}: %{y:.2f} %<extra></extra>'
    };
  }
  function plot(container, id, spec, wide) { DeconflictPage.plot(pending, container, id, spec, wide); }
  function shellQuote(s) { return /^[A-Za-z0-9_\/.,:=+-]+$/.test(s) ? s : "'" + s.replace(/'/g, "'\\''") + "'"; }

  // ---------------------------------------------------------------- the sweep

  function sweepPage(main, toc) {
    var sm = data.summary, per = sm.per_strategy, names = sm.strategies;
    var fraction = sm.model && isNum(sm.model.r_collision_fraction) ? sm.model.r_collision_fraction : 0.1;
    document.getElementById('lede').textContent = 'Model ' + sm.model_file + ', seed ' + sm.seed + ', ' +
      sm.encounters_done + ' of ' + sm.encounters + ' encounters, strategies ' + names.join(', ') + '. ' + sm.integration +
      '. Loss of separation: d_min < r_safe; near collision: d_min < ' + fraction + ' r_safe. Rates with 95 % Wilson intervals.';
    if (!sm.complete) {
      main.appendChild(el('p', { className: 'banner', text: 'Incomplete: ' + sm.encounters_done + ' of ' + sm.encounters +
        ' encounters done (the sweep was interrupted); deconflict sweep --resume ' + data.dir + ' finishes it.' }));
    }

    var s = section(main, 'rates', 'Rates per strategy', toc);
    s.appendChild(table(['strategy', 'provenance', 'encounters', 'loss of separation', 'near collision', 'induced loss',
      'resolved loss', 'closer than none', 'risk ratio vs none [95 %]', 'd_min/r_safe p01', 'p50'],
      per.map(function (p) {
        return [p.strategy, p.provenance, String(p.encounters), pct(p.loss_of_separation), pct(p.near_collision),
          countPct(p.induced_loss_of_separation), countPct(p.resolved_loss_of_separation), countPct(p.closer_than_none),
          ratioText(p.risk_ratio), fmt(p.d_min_over_r_safe.p01, 3), fmt(p.d_min_over_r_safe.p50, 3)];
      }), [2, 3, 4, 5, 6, 7, 8, 9, 10]));
    if (sm.versus_none) {
      s.appendChild(el('p', { className: 'note', text: 'Against none: ' + sm.versus_none + '. Risk ratio: ' + sm.risk_ratio_interval + '.' }));
    }
    var overall = el('div', { className: 'plots' });
    s.appendChild(overall);
    plot(overall, 'loss-rate', { kind: 'loss-rate', traces: [
      rateBars('loss of separation', 0, names, per.map(function (p) { return p.loss_of_separation; })),
      rateBars('induced loss', 1, names, per.map(function (p) { return p.induced_loss_of_separation; }))],
      layout: Object.assign(layout('Loss of separation and induced loss per strategy (95 % Wilson)', 'strategy', 'encounters (%)'), { barmode: 'group' }) });
    var rrNames = per.filter(function (p) { return p.risk_ratio && isNum(p.risk_ratio.value) && p.risk_ratio.value > 0; });
    plot(overall, 'risk-ratio', { kind: 'risk-ratio', traces: [{
      type: 'scatter', mode: 'markers', name: 'risk ratio', x: rrNames.map(function (p) { return p.strategy; }),
      y: rrNames.map(function (p) { return p.risk_ratio.value; }), marker: { size: 10, color: '#1f77b4' },
      error_y: { type: 'data', symmetric: false, visible: true,
        array: rrNames.map(function (p) { return p.risk_ratio.ci95 ? p.risk_ratio.ci95[1] - p.risk_ratio.value : 0; }),
        arrayminus: rrNames.map(function (p) { return p.risk_ratio.ci95 ? p.risk_ratio.value - p.risk_ratio.ci95[0] : 0; }) },
      hovertemplate: '%{x}: %{y:.4f}<extra></extra>' }],
      // Log axis, as risk ratios are read (0.1 and 10 equally far from 1); a ratio of 0 is in the table only.
      layout: Object.assign(layout('Risk ratio against none, paired (95 % interval; log axis)', 'strategy', 'risk ratio'),
        { yaxis: { type: 'log', exponentformat: 'power', title: { text: 'risk ratio' }, automargin: true },
          shapes: [{ type: 'line', xref: 'paper', x0: 0, x1: 1, y0: 1, y1: 1, line: { color: '#888', dash: 'dot' } }] }) });

    // Loss rate by motion kind and by intruder count.
    s = section(main, 'groups', 'Loss of separation by intruder motion and by intruder count', toc);
    var groups = el('div', { className: 'plots' });
    s.appendChild(groups);
    var motions = MOTIONS.filter(function (m) { return per.some(function (p) { return p.by_intruder_motion[m]; }); });
    plot(groups, 'by-motion', { kind: 'by-motion', traces: per.map(function (p, k) {
      return rateBars(p.strategy, k, motions, motions.map(function (m) { return (p.by_intruder_motion[m] || {}).loss_of_separation; }));
    }), layout: Object.assign(layout('Per intruder, by its motion: loss of separation against it', 'intruder motion', 'intruders (%)'), { barmode: 'group' }) });
    var countsSeen = {};
    per.forEach(function (p) { Object.keys(p.by_intruder_count).forEach(function (c) { countsSeen[c] = true; }); });
    var counts = Object.keys(countsSeen).sort(function (a, b) { return a - b; });
    plot(groups, 'by-count', { kind: 'by-count', traces: per.map(function (p, k) {
      return rateBars(p.strategy, k, counts.map(function (c) { return c + ' intruder' + (c === '1' ? '' : 's'); }),
        counts.map(function (c) { return (p.by_intruder_count[c] || {}).loss_of_separation; }));
    }), layout: Object.assign(layout('By intruder count: loss of separation', 'intruders in the encounter', 'encounters (%)'), { barmode: 'group' }) });

    // d_min / r_safe histograms, one per strategy.
    s = section(main, 'histograms', 'd_min / r_safe per strategy', toc);
    s.appendChild(el('p', { className: 'note', text: 'Bins of ' + data.d_min_over_r_safe.bin + ' r_safe; the last bar holds every encounter at ' +
      data.d_min_over_r_safe.max + ' r_safe or more. Count axis logarithmic. Red line: r_safe (loss of separation left of it); purple: the near-collision line, ' + fraction + ' r_safe.' }));
    var hists = el('div', { className: 'plots three' });
    s.appendChild(hists);
    var h = data.d_min_over_r_safe;
    names.forEach(function (name, k) {
      var c = h.counts[name] || [];
      var x = c.map(function (_, i) { return (i + 0.5) * h.bin; });
      var maxCount = Math.max.apply(null, c.concat([1]));
      plot(hists, 'hist-' + k, { kind: 'histogram', traces: [{
        type: 'bar', name: name, x: x, y: c.map(function (v) { return v > 0 ? v : null; }), width: h.bin, marker: { color: color(k) },
        hovertemplate: 'd_min/r_safe %{x:.2f}: %{y}<extra></extra>' }],
        layout: Object.assign(layout(name, 'd_min / r_safe', 'encounters (log)'), {
          showlegend: false, bargap: 0,
          yaxis: { type: 'log', dtick: 1, title: { text: 'encounters (log)' }, automargin: true, range: [-0.1, Math.log10(maxCount) + 0.3] },
          xaxis: { title: { text: 'd_min / r_safe' }, range: [0, h.max + h.bin], zeroline: false },
          shapes: [
            { type: 'line', x0: 1, x1: 1, yref: 'paper', y0: 0, y1: 1, line: { color: R_SAFE_COLOR, width: 2 } },
            { type: 'line', x0: fraction, x1: fraction, yref: 'paper', y0: 0, y1: 1, line: { color: NMAC_COLOR, width: 2, dash: 'dash' } }],
          annotations: [
            { x: 1, yref: 'paper', y: 1, text: 'r_safe', showarrow: false, xanchor: 'left', font: { color: R_SAFE_COLOR, size: 11 } },
            { x: fraction, yref: 'paper', y: 0.92, text: 'near collision', showarrow: false, xanchor: 'left', font: { color: NMAC_COLOR, size: 11 } }]
        }) });
    });

    // Manoeuvre costs.
    s = section(main, 'costs', 'Manoeuvre cost distributions', toc);
    s.appendChild(el('p', { className: 'note', text: 'Per encounter, ' + (data.costs[0] ? data.costs.length : 0) +
      ' cost fields of encounters.jsonl in equal bins from 0 to the largest value of any strategy; count axis logarithmic. Means and p95 per strategy: summary.json manoeuvre_cost.' }));
    var costPlots = el('div', { className: 'plots' });
    s.appendChild(costPlots);
    data.costs.forEach(function (c) {
      plot(costPlots, 'cost-' + c.field, { kind: 'cost', traces: names.map(function (name, k) {
        var v = c.counts[name] || [];
        return { type: 'scatter', mode: 'lines', line: { shape: 'hvh', color: color(k), width: 1.6 }, name: name,
          x: v.map(function (_, i) { return (i + 0.5) * c.bin; }), y: v.map(function (n) { return n > 0 ? n : null; }),
          connectgaps: false, hovertemplate: name + ' %{x:.1f}: %{y}<extra></extra>' };
      }), layout: Object.assign(layout(COST_LABELS[c.field] || c.field, COST_LABELS[c.field] || c.field, 'encounters (log)'),
        { yaxis: { type: 'log', dtick: 1, title: { text: 'encounters (log)' }, automargin: true } }) });
    });
    s.appendChild(table(['strategy', 'path deviation m mean / p95', 'plan offset m', 'time off plan s', 'extra distance m', 'manoeuvred'],
      per.map(function (p) {
        var m = p.manoeuvre_cost;
        function two(f) { return fmt(m[f].mean, 1) + ' / ' + fmt(m[f].p95, 1); }
        return [p.strategy, two('path_deviation_m'), two('plan_offset_m'), two('time_off_plan_s'), two('extra_distance_m'), pct(p.manoeuvres.encounters)];
      }), [1, 2, 3, 4, 5]));

    // Against none, encounter by encounter.
    var scatterNames = Object.keys(data.scatter);
    if (scatterNames.length) {
      s = section(main, 'versus-none', 'd_min against none\'s, encounter by encounter', toc);
      s.appendChild(el('p', { className: 'note', text: 'Each point one encounter: x the d_min of none (flying its plan), y the strategy\'s. ' +
        'Below the diagonal the strategy ended closer than doing nothing. Red: induced loss (none kept separation); green: resolved ' +
        '(none lost it); orange: lost by both; grey: neither. Every encounter lost by either or closer than none is drawn first, the others thinned evenly.' }));
      var sp = el('div', { className: 'plots' });
      s.appendChild(sp);
      names.forEach(function (name, k) {
        var d = data.scatter[name];
        if (!d) return;
        var top = Math.max.apply(null, d.none_d_min_m.concat(d.d_min_m).concat([1]));
        var traces = ['neither', 'resolved', 'both', 'induced'].map(function (kind) {
          var ix = [];
          d.kind.forEach(function (kd, i) { if (kd === kind) ix.push(i); });
          return { type: 'scattergl', mode: 'markers', name: kind, marker: { color: KIND_COLORS[kind], size: kind === 'neither' ? 4 : 6, opacity: 0.8 },
            x: ix.map(function (i) { return d.none_d_min_m[i]; }), y: ix.map(function (i) { return d.d_min_m[i]; }),
            text: ix.map(function (i) { return 'encounter ' + d.index[i]; }),
            hovertemplate: '%{text}<br>none %{x:.1f} m<br>' + name + ' %{y:.1f} m<extra>' + kind + '</extra>' };
        });
        traces.push({ type: 'scatter', mode: 'lines', name: 'y = x', x: [0, top], y: [0, top], line: { color: '#555', dash: 'dot', width: 1 }, hoverinfo: 'skip' });
        plot(sp, 'scatter-' + k, { kind: 'scatter', traces: traces, layout: layout(name + ' (' + d.shown + ' of ' + d.of + ' encounters drawn)',
          'none\'s d_min (m)', name + '\'s d_min (m)') });
      });
    }

    // The worst encounters.
    s = section(main, 'worst', 'Worst encounters, deepest intrusion first', toc);
    s.appendChild(el('p', { className: 'note', text: 'Each replays exactly from the sweep\'s seed and index: the command rebuilds it as a scenario, re-flies it and, with --report, writes its run report in the sweep directory (linked here once it exists; write this page again to pick it up).' }));
    per.forEach(function (p) {
      var d = el('details', p === per[0] ? { open: '' } : null, [el('summary', { text: p.strategy + ': ' + p.worst.length + ' encounters' })]);
      d.appendChild(table(['index', 'd_min/r_safe', 'd_min m', 'r_safe m', 't_d_min s', 'intruders', 'phase', 'infeasible', 'replay'],
        p.worst.map(function (w) {
          var key = w.index + '-' + p.strategy;
          var cmd = 'deconflict replay ' + shellQuote(data.dir) + ' --encounter ' + w.index + ' --strategy ' + p.strategy + ' --report';
          var cell = el('span', null, [el('code', { text: cmd })]);
          if (data.replays[key]) cell.appendChild(el('span', null, [' ', el('a', { href: data.replays[key], text: 'report' })]));
          return [String(w.index), fmt(w.d_min_over_r_safe, 3), fmt(w.d_min_m, 1), fmt(w.r_safe_m, 1), fmt(w.t_d_min_s, 2),
            w.intruders.join(', '), w.phase_at_d_min, String(w.infeasible_samples), cell];
        }), [0, 1, 2, 3, 4, 7]));
      s.appendChild(d);
    });
    document.getElementById('footer').textContent = 'Made by deconflict report from the sweep directory ' + data.dir +
      ' (summary.json for every figure and rate, encounters.jsonl for the histograms and the scatter). Self-contained: works offline.';
  }

  // ---------------------------------------------------------------- degrade

  function levelText(l) {
    var s = l.sensing, w = l.wind;
    var position = fmt(s.position_sigma_h_m, 1) + ' / ' + fmt(s.position_sigma_v_m, 1) +
      (s.position_sigma_per_km_m ? ' + ' + fmt(s.position_sigma_per_km_m, 1) + ' per km' : '');
    var dropouts = fmt(s.dropout_probability, 3) + ' + bursts ' + fmt(s.burst_probability, 3) + ' x ' + fmt(s.burst_mean_s, 1) + ' s';
    var wind = (w.speed_mps || w.gust_sigma_h_mps || w.gust_sigma_v_mps)
      ? fmt(w.speed_mps, 1) + ' m/s, gusts ' + fmt(w.gust_sigma_h_mps, 2) + ' / ' + fmt(w.gust_sigma_v_mps, 2) + ' m/s, tau ' + fmt(w.gust_correlation_s, 1) + ' s'
      : 'none';
    return [l.name, s.preset, position, fmt(s.velocity_sigma_h_mps, 2) + ' / ' + fmt(s.velocity_sigma_v_mps, 2), fmt(s.latency_s, 1),
      s.update_period_s ? fmt(s.update_period_s, 1) : 't_sam', dropouts, s.detection_range_m ? fmt(s.detection_range_m, 0) : 'unlimited',
      wind, fmt(l.limits.t_phi_s, 2), fmt(l.limits.t_theta_s, 2)];
  }

  function degradePage(main, toc) {
    var d = data.degrade, names = d.levels.map(function (l) { return l.name; });
    document.getElementById('lede').textContent = 'Model ' + d.model_file + ', seed ' + d.seed + ', ' + d.encounters +
      ' encounters per level, the same at every level. Loss of separation: d_min < r_safe on the true states; bars: 95 % Wilson intervals. ' +
      'The levels are categories in the order given, not a scale.';
    function cell(level, strategy) {
      return (d.results || []).filter(function (r) { return r.level === level && r.strategy === strategy; })[0] || {};
    }
    var s = section(main, 'degrade-rates', 'Loss of separation at each level', toc);
    var plots = el('div', { className: 'plots' });
    s.appendChild(plots);
    // none, the reference, is in the tables; drawn, its rate (every encounter, on most models) would flatten the rest.
    var drawn = d.strategies.length > 1 ? d.strategies.filter(function (st) { return st !== 'none'; }) : d.strategies;
    plot(plots, 'degrade-plot', { kind: 'degrade', traces: drawn.map(function (st) {
      var k = d.strategies.indexOf(st);
      return rateBars(st, k, names, names.map(function (n) { return cell(n, st).loss_of_separation; }));
    }), layout: Object.assign(layout('Loss-of-separation rate per level and strategy (95 % Wilson)', 'level', 'loss of separation (%)'),
      { barmode: 'group', xaxis: { type: 'category', title: { text: 'level' }, automargin: true } }) }, true);
    s.appendChild(table(['strategy'].concat(names), d.strategies.map(function (st) {
      return [st].concat(names.map(function (n) { return pct(cell(n, st).loss_of_separation); }));
    }), names.map(function (_, i) { return i + 1; })));
    s.appendChild(el('h3', { text: 'Near collision (d_min < ' + d.r_collision_fraction + ' r_safe)' }));
    s.appendChild(table(['strategy'].concat(names), d.strategies.map(function (st) {
      return [st].concat(names.map(function (n) { return pct(cell(n, st).near_collision); }));
    }), names.map(function (_, i) { return i + 1; })));
    if ((d.results || []).some(function (r) { return r.risk_ratio; })) {
      s.appendChild(el('h3', { text: 'Against none at each level: induced loss and paired risk ratio' }));
      s.appendChild(table(['strategy'].concat(names.map(function (n) { return n + ' induced'; })).concat(names.map(function (n) { return n + ' risk ratio'; })),
        d.strategies.map(function (st) {
          return [st].concat(names.map(function (n) { return countPct(cell(n, st).induced_loss_of_separation); }))
            .concat(names.map(function (n) { return ratioText(cell(n, st).risk_ratio); }));
        }), names.concat(names).map(function (_, i) { return i + 1; })));
      s.appendChild(el('p', { className: 'note', text: 'Induced: a loss where none kept separation on the same encounter and level. Risk ratio: ' + d.risk_ratio_interval + '.' }));
    }
    s = section(main, 'levels', 'Levels', toc);
    s.appendChild(table(['level', 'sensing', 'position sigma h / v (m)', 'velocity sigma h / v (m/s)', 'latency (s)', 'update (s)',
      'dropouts', 'detection range (m)', 'wind', 'T_phi (s)', 'T_theta (s)'], d.levels.map(levelText), [4, 5, 7, 9, 10]));
    s.appendChild(el('p', { className: 'note', text: 'Dropouts: the probability that a report is lost, plus bursts (probability per report that a burst starts x its mean length). Radar\'s position sigma grows per km of range.' }));
    document.getElementById('footer').textContent = 'Made by deconflict degrade (and deconflict report DIR) from degrade.json. Self-contained: works offline.';
  }

  // ---------------------------------------------------------------- the page

  function build() {
    var main = document.getElementById('page');
    main.textContent = '';
    var toc = document.getElementById('toc');
    if (data.kind === 'sweep') sweepPage(main, toc);
    else if (data.kind === 'degrade') degradePage(main, toc);
    else throw new Error('unknown page kind ' + data.kind);
    return DeconflictPage.drawInTurn(pending, CONFIG, status);
  }

  DeconflictPage.run(build, status, showError);
})();

// Opens a deconflict HTML report in Debian's chromium (headless, through playwright-core) and checks that it
// rendered: every plot container holds a Plotly graph with data, the expected plots are there, the browser console
// has no errors and no request left the page. Saves a screenshot.
//
// It also checks that the page tells the truth as drawn (issue 20): no plot title under Plotly's toolbar, no legend
// over an axis title, no two d_min labels over each other, the x-y axes spanning the data (not ten times it),
// every run's phases shown on every time plot, a phase colour never meaning a run, and the snapshot view showing at
// its slider's instant the positions of the data, the safety sphere about each intruder and what was seen.
//
// Usage: node check_report.mjs REPORT.html SCREENSHOT.png [--sections N] [--expect-phases nominal,avoiding,...]
//        [--expect-first-alert T] [--expect-seed S] [--expect-es-robust-table] [--chromium PATH] [--node-modules DIR]
// --expect-phases: the flown path of the 3-D and x-y plots must have a trace of each of these phases.
// --expect-first-alert T: every run's events have exactly one first alert, at T s, and the summary says T.
// --expect-seed S: the summary shows the seed S, digit for digit.
// --expect-bands: every section has a run with bands.csv, drawn as a track compass and a vertical-speed tape.
// --expect-es-robust-table: the paper table of es-robust beside es is there, with the paper.json's figures.
// --compare: the page of `deconflict compare` (no run section): its tables and heat maps show compare.json's
//   figures, and its parameters are shown as they are (no "150.0000").
// Exit status: 0 pass, 1 fail (the reasons are printed), 2 usage.
import path from 'node:path';
import { browserOptions, checkPage, takeBrowserOption } from './page_check.mjs';

const args = process.argv.slice(2);
const positional = [];
const options = { sections: 1, phases: [], firstAlert: null, seed: null, robustTable: false, ...browserOptions() };
for (let i = 0; i < args.length; i++) {
  const taken = takeBrowserOption(args, i, options);
  if (taken >= 0) i = taken;
  else if (args[i] === '--sections') options.sections = Number(args[++i]);
  else if (args[i] === '--expect-first-alert') options.firstAlert = Number(args[++i]);
  else if (args[i] === '--expect-seed') options.seed = args[++i];
  else if (args[i] === '--expect-es-robust-table') options.robustTable = true;
  else if (args[i] === '--compare') { options.compare = true; options.sections = 0; }
  else if (args[i] === '--expect-bands') options.bands = true;
  else if (args[i] === '--expect-phases') options.phases = args[++i].split(',').filter(Boolean);
  else positional.push(args[i]);
}
if (positional.length !== 2 || !(options.sections >= 1 || options.compare)) {
  console.error('usage: node check_report.mjs REPORT.html SCREENSHOT.png [--sections N] [--expect-phases a,b] [--chromium PATH] [--node-modules DIR]');
  process.exit(2);
}
const [reportPath, screenshotPath] = positional.map((p) => path.resolve(p));

const PLOTS_PER_SECTION = ['trajectory-3d', 'plane-xy', 'distance', 'bank', 'elevation-command', 'attitude', 'alert-level', 'snapshot'];
const BANDS_PLOTS = ['bands'];  // sections with a run of bands.csv (run --bands)
const ROBUST_PLOTS = ['turn-rate-estimate', 'acceleration-estimate', 'tube'];  // sections with an es-robust run
const TIME_PLOTS = ['distance', 'bank', 'elevation-command', 'attitude'];
const PHASE_COLORS = ['#1f77b4', '#d62728', '#ff7f0e', '#2ca02c'];
await checkPage('check_report', reportPath, options, async (page, failures) => {
  const result = await page.evaluate(() => {
    const plots = Array.from(document.querySelectorAll('.plot')).map((div) => {
      const traces = Array.isArray(div.data) ? div.data : [];
      const points = traces.map((t) => {
        const xs = t.x || [];
        return Array.isArray(xs) ? xs.filter((v) => v !== null && v !== undefined).length : 0;
      });
      return {
        id: div.id,
        kind: div.dataset.kind,
        rendered: !!div._fullLayout && !!div.querySelector('.main-svg'),
        webgl: !!div.querySelector('canvas'),
        traces: traces.length,
        tracesWithData: points.filter((n) => n >= 2).length,
        maxPoints: points.length ? Math.max(...points) : 0,
        names: traces.map((t) => String(t.name || '')),
      };
    });
    const data = JSON.parse(document.getElementById('report-data').textContent);
    return {
      status: window.deconflictReport,
      robustSections: (data.sections || []).filter((sec) => sec.runs.some((r) => r.tracks && r.tracks.length)).length,
      bandsSections: (data.sections || []).filter((sec) => sec.runs.some((r) => r.bands && r.bands.t.length)).length,
      comparePlots: document.querySelectorAll('#compare .plot').length,
      sections: document.querySelectorAll('section.scenario').length,
      tables: document.querySelectorAll('table').length,
      eventRows: document.querySelectorAll('.events tbody tr').length,
      plots,
    };
  });

  const s = result.status;
  if (s.errors.length) failures.push(`report script errors: ${s.errors.join(' | ')}`);
  if (result.sections !== options.sections) failures.push(`expected ${options.sections} section(s), found ${result.sections}`);
  const robustSections = result.robustSections;
  if (options.bands && result.bandsSections !== options.sections) failures.push(`expected bands in every section, found ${result.bandsSections}`);
  const expectedPlots = options.sections * PLOTS_PER_SECTION.length + robustSections * ROBUST_PLOTS.length +
    result.bandsSections * BANDS_PLOTS.length +
    (options.compare ? result.comparePlots : 0);
  if (options.compare && result.comparePlots < 2) failures.push(`the compare page has ${result.comparePlots} plots`);
  if (result.plots.length !== expectedPlots) failures.push(`expected ${expectedPlots} plot containers, found ${result.plots.length}`);
  if (s.plots !== result.plots.length) failures.push(`the script drew ${s.plots} of ${result.plots.length} plots`);
  for (const kind of PLOTS_PER_SECTION) {
    const n = result.plots.filter((p) => p.kind === kind).length;
    if (n !== options.sections) failures.push(`plot '${kind}': expected ${options.sections}, found ${n}`);
  }
  for (const p of result.plots) {
    if (!p.rendered) failures.push(`${p.id}: not rendered by Plotly`);
    if (p.traces === 0 || p.tracesWithData === 0) failures.push(`${p.id}: no trace with data (${p.traces} traces)`);
    if (p.kind === 'trajectory-3d' && !p.webgl) failures.push(`${p.id}: no WebGL canvas for the 3-D scene`);
    if (p.kind === 'trajectory-3d' && p.traces < 4) failures.push(`${p.id}: expected plan, flown path, intruder and spheres, found ${p.traces} traces`);
    if (p.kind === 'trajectory-3d' || p.kind === 'plane-xy') {
      for (const phase of options.phases) {
        if (!p.names.some((n) => n.endsWith(' ' + phase))) failures.push(`${p.id}: no flown-path trace of phase '${phase}'`);
      }
    }
    if (p.kind === 'distance' && p.maxPoints < 100) failures.push(`${p.id}: distance curve has only ${p.maxPoints} points`);
  }
  if (!options.compare && result.eventRows < 2) failures.push(`events table has ${result.eventRows} rows (expected at least start and end)`);

  failures.push(...await truthChecks(page, options));

  await page.screenshot({ path: screenshotPath, fullPage: true });

  const byKind = result.plots.map((p) => `${p.kind}:${p.traces}`).join(' ');
  console.log(`check_report: ${result.sections} section(s), ${result.plots.length} plots (${byKind}), ${s.traces} traces, ` +
    `${result.eventRows} event rows, screenshot ${screenshotPath}`);
});

// ---------------------------------------------------------------------------------------------------------- truth

function overlap(a, b) {
  return a && b && a.width > 0 && b.width > 0 && a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom;
}

async function truthChecks(page, opts) {
  const out = [];
  // Plotly shows its toolbar on hover: hover each plot, then compare the toolbar with the plot's title.
  const plotIds = await page.$$eval('.plot', (divs) => divs.map((d) => d.id || null));
  const plots = await page.$$('.plot');
  for (let i = 0; i < plots.length; i++) {
    await plots[i].scrollIntoViewIfNeeded();
    await plots[i].hover({ position: { x: 40, y: 60 } });
    const r = await plots[i].evaluate((div) => {
      const rect = (e) => { if (!e) return null; const b = e.getBoundingClientRect(); return { left: b.left, right: b.right, top: b.top, bottom: b.bottom, width: b.width }; };
      const bar = div.querySelector('.modebar');
      const figure = div.closest('figure');
      const caption = figure && figure.querySelector(':scope > figcaption');
      const inPlotTitle = div.querySelector('.gtitle');
      return { bar: rect(bar), titles: [rect(caption), rect(inPlotTitle)].filter((x) => x), caption: caption ? caption.textContent : '' };
    });
    if (!r.caption) out.push(`${plotIds[i]}: no title above the plot`);
    for (const t of r.titles) if (overlap(t, r.bar)) out.push(`${plotIds[i]}: Plotly's toolbar covers the plot's title`);
  }
  out.push(...await page.evaluate(({ PHASE_COLORS, TIME_PLOTS }) => {
    const bad = [];
    const rect = (e) => { const b = e.getBoundingClientRect(); return { left: b.left, right: b.right, top: b.top, bottom: b.bottom, width: b.width }; };
    const overlap = (a, b) => a.width > 0 && b.width > 0 && a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom;
    const data = JSON.parse(document.getElementById('report-data').textContent);
    const sections = Array.from(document.querySelectorAll('section.scenario'));
    sections.forEach((node, si) => {
      const section = data.sections[si];
      node.querySelectorAll('.plot').forEach((div) => {
        const kind = div.dataset.kind, name = div.id;
        // A legend never covers an axis title.
        const legend = div.querySelector('.legend');
        div.querySelectorAll('.xtitle, .ytitle').forEach((t) => {
          if (legend && overlap(rect(legend), rect(t))) bad.push(`${name}: the legend covers the axis title '${t.textContent}'`);
        });
        // Nor the tick labels or the plot area; and an axis title sits outside the plot area.
        const area = div.querySelector('.draglayer .xy .nsewdrag');
        if (legend && area && overlap(rect(legend), rect(area)) && div.layout.legend && div.layout.legend.orientation === 'h')
          bad.push(`${name}: the legend covers the plot area`);
        div.querySelectorAll('.xtick text').forEach((t) => {
          if (legend && overlap(rect(legend), rect(t))) bad.push(`${name}: the legend covers the tick label '${t.textContent}'`);
        });
        div.querySelectorAll('.xtitle').forEach((t) => {
          if (area && overlap(rect(area), rect(t))) bad.push(`${name}: the axis title '${t.textContent}' is inside the plot area`);
          div.querySelectorAll('.xtick text').forEach((k) => {
            if (overlap(rect(k), rect(t))) bad.push(`${name}: the axis title '${t.textContent}' covers the tick label '${k.textContent}'`);
          });
        });
        // No two d_min labels over each other.
        const labels = Array.from(div.querySelectorAll('.annotation')).filter((a) => /d_min/.test(a.textContent))
          .map((a) => ({ text: a.textContent, r: rect(a.querySelector('.annotation-text-g') || a) }));
        for (let i = 0; i < labels.length; i++)
          for (let j = i + 1; j < labels.length; j++)
            if (overlap(labels[i].r, labels[j].r)) bad.push(`${name}: the labels '${labels[i].text}' and '${labels[j].text}' overlap`);
        // The x-y axes span the data, not many times it.
        if (kind === 'plane-xy') {
          const lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
          const take = (axis, v) => { if (typeof v === 'number' && isFinite(v)) { lo[axis] = Math.min(lo[axis], v); hi[axis] = Math.max(hi[axis], v); } };
          div.data.forEach((t) => { (t.x || []).forEach((v) => take(0, v)); (t.y || []).forEach((v) => take(1, v)); });
          (div.layout.shapes || []).forEach((sh) => { take(0, sh.x0); take(0, sh.x1); take(1, sh.y0); take(1, sh.y1); });
          ['xaxis', 'yaxis'].forEach((ax, a) => {
            const range = div._fullLayout[ax].range, span = Math.abs(range[1] - range[0]), dataSpan = hi[a] - lo[a];
            if (span > 1.3 * dataSpan + 100) bad.push(`${name}: ${ax} spans ${span.toFixed(0)} m for ${dataSpan.toFixed(0)} m of data`);
          });
        }
        // Every run's phases on every time plot, each under its own run's name.
        if (TIME_PLOTS.indexOf(kind) >= 0) {
          const shapes = (div.layout.shapes || []).map((sh) => String(sh.name || ''));
          section.runs.forEach((run) => {
            const want = (run.phases || []).filter((p) => p.phase !== 'nominal').length;
            const got = shapes.filter((n) => n.startsWith('phase ') && n.endsWith(' of ' + run.label)).length;
            if (got !== want) bad.push(`${name}: ${got} of the ${want} phase intervals of run '${run.label}' shown`);
          });
        }
        // A phase colour means a phase: only the flown path by phase and the snapshot's ownship marker use one.
        (div.data || []).forEach((t) => {
          const color = t.line && typeof t.line.color === 'string' ? t.line.color.toLowerCase() : null;
          const isPhasePath = / (nominal|avoiding|holding|recovering)$/.test(String(t.name || ''));
          if (color && PHASE_COLORS.indexOf(color) >= 0 && !isPhasePath) bad.push(`${name}: '${t.name}' is drawn in a phase's colour`);
        });
      });
    });
    return bad;
  }, { PHASE_COLORS, TIME_PLOTS }));
  out.push(...await snapshotChecks(page));
  out.push(...await alertAndBandsChecks(page));
  if (opts.compare) out.push(...await page.evaluate(() => {
    const bad = [];
    const c = JSON.parse(document.getElementById('report-data').textContent).compare;
    if (!c) return ['no compare data in the page'];
    const cells = Array.from(document.querySelectorAll('#compare table'))[0].querySelectorAll('tbody tr');
    if (cells.length !== c.case7.length) bad.push(`the case 7 table has ${cells.length} rows for ${c.case7.length} strategies`);
    c.case7.forEach((r, i) => {
      const shown = cells[i] && cells[i].cells[2].textContent;
      if (shown !== r.d_min_minus_r_safe_m.toFixed(1)) bad.push(`case 7 ${r.strategy}: d_min - r_safe shows '${shown}', compare.json ${r.d_min_minus_r_safe_m}`);
    });
    const maps = Array.from(document.querySelectorAll('#compare .plot[data-kind="compare-grid"]'));
    if (maps.length !== c.grid.below_r_safe.length) bad.push(`${maps.length} heat maps for ${c.grid.below_r_safe.length} strategies`);
    maps.forEach((div, m) => {
      const b = c.grid.below_r_safe[m], t = div.data[0];
      let starred = 0;
      t.text.forEach((row) => row.forEach((x) => { if (String(x).startsWith('*')) starred += 1; }));
      if (starred !== b.count) bad.push(`${b.strategy}: ${starred} starred cells, compare.json counts ${b.count} below r_safe`);
      c.grid.cells.filter((cell) => cell.strategy === b.strategy).forEach((cell) => {
        const z = t.z[t.y.indexOf(cell.speed_b_mps)][t.x.indexOf(cell.speed_a_mps)];
        if (z !== cell.d_min_m) bad.push(`${b.strategy} at ${cell.speed_a_mps}/${cell.speed_b_mps}: the map has ${z}, compare.json ${cell.d_min_m}`);
      });
    });
    const params = Array.from(document.querySelectorAll('.compare-parameters tbody tr'));
    if (!params.length) bad.push('no parameter table');
    params.forEach((tr) => {
      const [name, key, value] = Array.from(tr.cells).map((td) => td.textContent);
      const v = (c.parameters[name] || {})[key];
      const want = typeof v === 'boolean' ? String(v) : Number.isInteger(v) ? String(v) : v === undefined ? '' : String(Number(v.toPrecision(6)));
      if (value !== want) bad.push(`parameter ${name}.${key}: shows '${value}', compare.json has ${JSON.stringify(v)}`);
    });
    return bad;
  }));
  out.push(...await page.evaluate((o) => {
    const bad = [];
    const data = JSON.parse(document.getElementById('report-data').textContent);
    const summaryCell = (node, figure, column) => {
      // The summary is the first table of a section (in its .summary-box).
      const row = Array.from(node.querySelector('.tables table').querySelectorAll('tbody tr')).find((tr) => tr.cells[0].textContent === figure);
      return row ? row.cells[column].textContent : null;
    };
    document.querySelectorAll('section.scenario').forEach((node, si) => {
      data.sections[si].runs.forEach((run, r) => {
        if (o.firstAlert !== null) {
          const alerts = run.events.list.filter((e) => /first alert/.test(e.text));
          if (alerts.length !== 1 || alerts[0].t_s !== o.firstAlert || alerts[0].kind !== 'alert')
            bad.push(`run '${run.label}': first alert events ${JSON.stringify(alerts)}, expected one at ${o.firstAlert} s`);
          const shown = summaryCell(node, 'first alert', r + 1);
          if (shown !== String(o.firstAlert)) bad.push(`run '${run.label}': the summary's first alert is '${shown}', expected ${o.firstAlert}`);
          const rows = Array.from(node.querySelectorAll('.events'))[r].querySelectorAll('tbody tr');
          const firstAlertRows = Array.from(rows).filter((tr) => /first alert/.test(tr.textContent));
          if (firstAlertRows.length !== 1 || Number(firstAlertRows[0].cells[0].textContent) !== o.firstAlert)
            bad.push(`run '${run.label}': the events table shows the first alert at ${firstAlertRows.map((tr) => tr.cells[0].textContent)}`);
        }
        if (o.seed !== null) {
          const shown = summaryCell(node, 'seed', r + 1);
          if (shown !== o.seed) bad.push(`run '${run.label}': the summary shows seed '${shown}', expected ${o.seed}`);
        }
        // "within limits" is about the applied commands; the requested ones beyond a limit are counted beside it.
        const within = summaryCell(node, 'applied commands within limits *', r + 1);
        if (within === null) bad.push(`run '${run.label}': no row 'applied commands within limits'`);
        const reqMax = run.summary.bank_cmd_requested_max_deg, limit = run.summary.limits && run.summary.limits.bank_max_deg;
        const counted = Array.from(node.querySelectorAll('.summary-box tbody tr')).find((tr) => /^decisions requesting \|bank\|/.test(tr.cells[0].textContent));
        if (!counted) bad.push(`run '${run.label}': no count of the bank commands requested beyond the limit`);
        else if (reqMax > limit + 1e-3 && /^0 of/.test(counted.cells[r + 1].textContent))
          bad.push(`run '${run.label}': requested ${reqMax} deg beyond the limit ${limit} deg, yet counted '${counted.cells[r + 1].textContent}'`);
        // Both distances from the plan, under summary.json's names.
        ['max_path_deviation_m', 'max_plan_offset_m'].forEach((field) => {
          const row = Array.from(node.querySelectorAll('.summary-box tbody tr')).find((tr) => tr.cells[tr.cells.length - 1].textContent === field);
          if (!row) bad.push(`run '${run.label}': no summary row named ${field}`);
          else if (row.cells[r + 1].textContent !== (run.summary[field] >= 100 ? run.summary[field].toFixed(1) : run.summary[field].toFixed(2)) &&
                   !(run.summary[field] === 0 && row.cells[r + 1].textContent === '0'))
            bad.push(`run '${run.label}': ${field} shows '${row.cells[r + 1].textContent}' for ${run.summary[field]}`);
        });
      });
    });
    if (o.robustTable) {
      const box = document.getElementById('paper-es-robust');
      if (!box) bad.push('no es-robust table in the paper section');
      else {
        const rows = box.querySelectorAll('tbody tr');
        if (rows.length !== data.paper.cases.length) bad.push(`the es-robust table has ${rows.length} rows for ${data.paper.cases.length} cases`);
        data.paper.cases.forEach((c, i) => {
          const robust = c.whole_run.find((w) => w.strategy === 'es-robust');
          const cell = rows[i] && rows[i].cells[2].textContent;
          if (cell !== robust.d_min_minus_r_safe_m.toFixed(1)) bad.push(`case ${c.case}: es-robust d_min - r_safe shows '${cell}', paper.json ${robust.d_min_minus_r_safe_m}`);
        });
      }
    }
    return bad;
  }, opts));
  return out;
}

// The alert-level strip shows each run's intervals as the data have them, in their level's colour; the bands view
// follows the snapshot's slider: moved to every tenth decision as a user would, it shows that decision's track and
// vertical-speed bands (centre and width of each, region by colour) and the ownship's track.
async function alertAndBandsChecks(page) {
  const sections = await page.$$('section.scenario');
  const out = [];
  const LEVEL_COLORS = ['#d9d9d9', '#ffd84d', '#f4a100', '#b2182b'];
  const REGION_COLORS = { none: '#d9f0d3', far: '#ffd84d', mid: '#f4a100', near: '#b2182b', recovery: '#1a9850' };
  for (let si = 0; si < sections.length; si++) {
    out.push(...await sections[si].evaluate(async (node, { si, LEVEL_COLORS, REGION_COLORS }) => {
      const bad = [];
      const data = JSON.parse(document.getElementById('report-data').textContent);
      const section = data.sections[si], id = node.id;
      const strip = node.querySelector('.plot[data-kind="alert-level"]');
      if (strip) {
        section.runs.forEach((run) => {
          (run.alert_levels || []).forEach((iv) => {
            const trace = strip.data.find((t) => t.line && t.line.color === LEVEL_COLORS[iv.level] &&
              (section.runs.length === 1 || String(t.name).startsWith(run.label)));
            const at = trace ? trace.x.findIndex((x, q) => x === iv.start_s && trace.x[q + 1] === iv.end_s) : -1;
            if (at < 0) bad.push(`${id} alert strip: level ${iv.level} from ${iv.start_s} to ${iv.end_s} s not drawn`);
          });
        });
      }
      const run = section.runs[0];
      if (!run.bands || !run.bands.t.length) return bad;
      const slider = node.querySelector('.snapshot-slider');
      const view = window.deconflictReport.bands[id];
      if (!view) { bad.push(`${id}: bands.csv read but no bands view`); return bad; }
      const plot = node.querySelector('.plot[data-kind="bands"]');
      let checked = 0;
      for (let k = 0; k < run.t.length; k += Math.max(1, Math.floor(run.t.length / 12))) {
        slider.value = String(k);
        slider.dispatchEvent(new Event('input'));
        await window.deconflictReport.snapshots[id].drawn();
        await view.drawn();
        let j = 0;
        run.bands.t.forEach((t, q) => { if (t <= run.t[k] + 1e-9) j = q; });
        if (view.index !== j) { bad.push(`${id} bands: at t ${run.t[k]} the view shows decision ${view.index}, expected ${j}`); continue; }
        for (const [list, type] of [[run.bands.horizontal_direction_deg[j], 'barpolar'], [run.bands.vertical_speed_mps[j], 'bar']]) {
          for (const band of list) {
            const trace = plot.data.find((t) => t.type === type && t.marker.color === REGION_COLORS[band[2]]);
            const ok = trace && (type === 'barpolar'
              ? trace.theta.some((c, q) => Math.abs(c - (band[0] + band[1]) / 2) < 1e-9 && Math.abs(trace.width[q] - (band[1] - band[0])) < 1e-9)
              : trace.base.some((b0, q) => b0 === band[0] && Math.abs(trace.y[q] - (band[1] - band[0])) < 1e-9));
            if (!ok) bad.push(`${id} bands at t ${run.bands.t[j]}: ${type} band [${band[0]}, ${band[1]}] ${band[2]} not drawn`);
          }
        }
        const own = plot.data.find((t) => t.type === 'scatterpolar');
        if (!own || own.theta[0] !== run.bands.track_deg[j]) bad.push(`${id} bands: the ownship's track is not ${run.bands.track_deg[j]} deg`);
        ++checked;
      }
      if (checked < 5) bad.push(`${id} bands: only ${checked} instants checked`);
      if (!run.bands.horizontal_direction_deg.some((l) => l.some((b) => b[2] !== 'none'))) bad.push(`${id} bands: never anything but none`);
      return bad;
    }, { si, LEVEL_COLORS, REGION_COLORS }));
  }
  return out;
}

// The snapshot view at the closest approach: moved there with its slider as a user would.
async function snapshotChecks(page) {
  const sections = await page.$$('section.scenario');
  const out = [];
  for (let si = 0; si < sections.length; si++) {
    const slider = await sections[si].$('.snapshot-slider');
    if (!slider) { out.push(`section ${si + 1}: no snapshot slider`); continue; }
    out.push(...await sections[si].evaluate(async (node, si) => {
      const bad = [];
      const data = JSON.parse(document.getElementById('report-data').textContent);
      const run = data.sections[si].runs[0], c = run.closest;
      if (!c) return bad;
      let k = 0;
      run.t.forEach((t, j) => { if (Math.abs(t - c.t_s) < Math.abs(run.t[k] - c.t_s)) k = j; });
      const slider = node.querySelector('.snapshot-slider');
      slider.value = String(k);
      slider.dispatchEvent(new Event('input'));
      const id = node.id;
      const view = window.deconflictReport.snapshots[id];
      await view.drawn();
      const time = node.querySelector('.snapshot-time').textContent;
      if (time !== 't = ' + run.t[k].toFixed(2) + ' s') bad.push(`${id} snapshot: slider at ${k} shows '${time}', the data's t is ${run.t[k]}`);
      const plot = node.querySelector('.snapshot-plot');
      const markers = plot.data.find((t) => t.name === 'aircraft at t');
      const own = run.ownship, b = run.intruders[c.intruder];
      const mx = markers.x, my = markers.y;
      if (mx[0] !== own.x_m[k] || my[0] !== own.y_m[k]) bad.push(`${id} snapshot: the ownship is drawn at (${mx[0]}, ${my[0]}), the data say (${own.x_m[k]}, ${own.y_m[k]})`);
      const bi = 1 + c.intruder;
      if (mx[bi] !== b.x_m[k] || my[bi] !== b.y_m[k]) bad.push(`${id} snapshot: ${b.id} is drawn at (${mx[bi]}, ${my[bi]}), the data say (${b.x_m[k]}, ${b.y_m[k]})`);
      const row = node.querySelector('.snapshot-table tr[data-id="' + b.id + '"]');
      const shownDistance = row ? Number(row.cells[4].textContent) : NaN;
      if (!(Math.abs(shownDistance - c.d_m) < 2)) bad.push(`${id} snapshot at the closest approach: distance to ${b.id} shows ${shownDistance}, d_min is ${c.d_m}`);
      const r = run.summary.r_safe_m;
      const outline = (plot.layout.shapes || []).find((sh) => sh.name === 'r_safe outline about ' + b.id);
      if (!outline || Math.abs((outline.x1 - outline.x0) / 2 - r) > 1e-6 || Math.abs((outline.x0 + outline.x1) / 2 - b.x_m[k]) > 1e-6)
        bad.push(`${id} snapshot: no r_safe circle of ${r} m about ${b.id}`);
      const dz = b.z_m[k] - own.z_m[k];
      if (Math.abs(dz) < r) {
        const cut = (plot.layout.shapes || []).find((sh) => /^r_safe sphere cut/.test(sh.name) && sh.name.endsWith(' about ' + b.id));
        const want = Math.sqrt(r * r - dz * dz);
        if (!cut || Math.abs((cut.x1 - cut.x0) / 2 - want) > 1e-6) bad.push(`${id} snapshot: the sphere's cut about ${b.id} is not ${want.toFixed(1)} m`);
      }
      if ((run.reports || []).some((rep) => rep.t && rep.t.length)) {
        const seen = plot.data.find((t) => /what the strategy saw/.test(t.name || ''));
        const rows = node.querySelectorAll('.snapshot-seen tbody tr');
        if (!seen || !rows.length) bad.push(`${id} snapshot: the run has reports but the view shows none`);
        else {
          // The latest report at or before the instant, as reports.csv has it.
          const rep = run.reports.find((x) => x.uav === bi);
          let j = -1;
          rep.t.forEach((t, q) => { if (t <= run.t[k]) j = q; });
          const shown = Array.from(rows).find((tr) => tr.cells[0].textContent === b.id);
          if (j >= 0 && (!shown || Number(shown.cells[1].textContent) !== Number(rep.t[j].toFixed(2)) || Number(shown.cells[3].textContent) !== Number(rep.x_m[j].toFixed(1))))
            bad.push(`${id} snapshot: ${b.id} seen as '${shown && shown.textContent}', reports.csv's latest is t ${rep.t[j]}, x ${rep.x_m[j]}`);
        }
      }
      return bad;
    }, si));
  }
  return out;
}

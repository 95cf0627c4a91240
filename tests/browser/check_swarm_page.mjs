// Opens the swarm page `deconflict report` writes (docs/swarm.md section 7) in Debian's chromium and checks that it
// shows what its data says: every plot drawn; the animation's aircraft at each frame tried (the first, the one with
// the most aircraft losing separation, the last) where the frame puts them and coloured by its phase; an r_safe
// circle about every aircraft in conflict, each found again here by brute force from the frame's positions; the
// losses begun by then marked; a loss's row moving the slider to its frame; the loss rate ending at summary.json's;
// the arrivals as summary.json counts them; and, for a study, one line per strategy against density with the pooled
// rates. Prints the page's load time (not a test: times are not asserted). Saves a screenshot.
//
// Usage: node check_swarm_page.mjs PAGE.html SCREENSHOT.png --expect-runs N --expect-density S [--chromium PATH]
//        [--node-modules DIR]      (S: strategies drawn against density, 0 for none)
// Exit status: 0 pass, 1 fail (the reasons are printed), 2 usage.
import path from 'node:path';
import { statSync } from 'node:fs';
import { browserOptions, checkPage, takeBrowserOption } from './page_check.mjs';

const args = process.argv.slice(2);
const positional = [];
const options = { runs: null, density: null, ...browserOptions() };
for (let i = 0; i < args.length; i++) {
  const taken = takeBrowserOption(args, i, options);
  if (taken >= 0) i = taken;
  else if (args[i] === '--expect-runs') options.runs = Number(args[++i]);
  else if (args[i] === '--expect-density') options.density = Number(args[++i]);
  else positional.push(args[i]);
}
if (positional.length !== 2 || !(options.runs >= 1) || !(options.density >= 0)) {
  console.error('usage: node check_swarm_page.mjs PAGE.html SCREENSHOT.png --expect-runs N --expect-density S');
  process.exit(2);
}
const [pagePath, screenshotPath] = positional.map((p) => path.resolve(p));
const SIDES = 24;  // swarm.js draws each circle with SIDES + 1 points and a gap
const PHASE_OF = { n: 'nominal', a: 'avoiding', h: 'holding', r: 'recovering', '-': 'scripted', x: 'arrived' };

await checkPage('check_swarm_page', pagePath, options, async (page, failures, { loadMs }) => {
  const base = await page.evaluate(() => {
    const plots = Array.from(document.querySelectorAll('.plot')).map((div) => ({
      id: div.id, kind: div.dataset.kind, rendered: !!div._fullLayout && !!div.querySelector('.main-svg'),
      traces: (div.data || []).map((t) => ({ name: String(t.name || ''), type: t.type, x: Array.from(t.x || []), y: Array.from(t.y || []) })),
    }));
    return { status: window.deconflictReport, plots, data: JSON.parse(document.getElementById('page-data').textContent),
      counts: Array.from(document.querySelectorAll('#arrival-counts tbody td')).map((c) => c.textContent),
      runRows: document.querySelectorAll('#runs-table tbody tr').length };
  });
  const s = base.status, data = base.data, anim = data.animated, summary = data.runs[0].summary;
  if (s.errors.length) failures.push(`page script errors: ${s.errors.join(' | ')}`);
  if (s.kind !== 'swarm') failures.push(`page kind ${s.kind}, expected swarm`);
  if (s.plots !== base.plots.length) failures.push(`the script drew ${s.plots} of ${base.plots.length} plots`);
  for (const p of base.plots) {
    if (!p.rendered) failures.push(`${p.id}: not rendered by Plotly`);
    if (!p.traces.some((t) => t.x.filter((v) => v !== null).length >= 1)) failures.push(`${p.id}: no trace with data`);
  }
  const plot = (id) => base.plots.find((p) => p.id === id);
  const trace = (p, name) => p && p.traces.find((t) => t.name === name);
  if (data.runs.length !== options.runs || base.runRows !== options.runs)
    failures.push(`runs: the data has ${data.runs.length}, the table ${base.runRows}, expected ${options.runs}`);

  // The animation, at three frames.
  const n = anim.frames.length;
  let most = 0;
  anim.frames.forEach((f, k) => { if (f.losing.length > anim.frames[most].losing.length) most = k; });
  for (const k of [...new Set([0, most, n - 1])]) {
    await page.evaluate((k) => {
      const slider = document.getElementById('swarm-slider');
      slider.value = String(k);
      slider.dispatchEvent(new Event('input'));
    }, k);
    await page.waitForFunction((k) => window.deconflictReport.drawnFrame === k, k, { timeout: 60000 });
    const drawn = await page.evaluate(() => {
      const div = document.getElementById('swarm-animation');
      return { traces: div.data.map((t) => ({ name: t.name, x: Array.from(t.x || []), y: Array.from(t.y || []), color: t.marker && t.marker.color })),
        readout: document.getElementById('swarm-time').textContent };
    });
    const f = anim.frames[k];
    for (const [code, name] of Object.entries(PHASE_OF)) {
      const want = [];
      for (let i = 0; i < anim.ids.length; i++) if (f.phase[i] === code && f.x[i] !== null) want.push(`${f.x[i]},${f.y[i]}`);
      const t = drawn.traces.find((d) => d.name === name);
      const got = t ? t.x.map((x, j) => `${x},${t.y[j]}`) : [];
      if (want.sort().join(' ') !== got.sort().join(' ')) failures.push(`frame ${k}: the ${name} aircraft drawn (${got.length}) are not the frame's (${want.length})`);
    }
    // In conflict: another aircraft within conflict_m at this frame, by brute force (the writer used its own search
    // on the exact positions, the frame holds whole metres: sure within 2 m of the line, possible beyond it; skipped
    // beyond 4,000 aircraft, where it would take minutes).
    if (anim.ids.length <= 4000) {
      const sure = { conflict: [], losing: [] }, possible = { conflict: [], losing: [] };
      for (let i = 0; i < anim.ids.length; i++) {
        if (f.x[i] === null) continue;
        let d = Infinity;
        for (let j = 0; j < anim.ids.length; j++) {
          if (j !== i && f.x[j] !== null) d = Math.min(d, Math.hypot(f.x[i] - f.x[j], f.y[i] - f.y[j], f.z[i] - f.z[j]));
        }
        if (d <= anim.conflict_m - 2) sure.conflict.push(i);
        if (d <= anim.conflict_m + 2) possible.conflict.push(i);
        if (d < anim.r_safe_m - 2) sure.losing.push(i);
        if (d < anim.r_safe_m + 2) possible.losing.push(i);
      }
      for (const what of ['conflict', 'losing']) {
        if (!sure[what].every((i) => f[what].includes(i)) || !f[what].every((i) => possible[what].includes(i)))
          failures.push(`frame ${k}: ${what}: the data lists ${f[what].length}, brute force finds ${sure[what].length} to ${possible[what].length}`);
      }
    }
    for (const [name, list] of [['r_safe about aircraft in conflict', f.conflict], ['r_safe about aircraft losing separation', f.losing]]) {
      const t = drawn.traces.find((d) => d.name === name);
      if (!t || t.x.length !== list.length * (SIDES + 2)) { failures.push(`frame ${k}: ${name}: ${t ? t.x.length : 'no'} points for ${list.length} circles`); continue; }
      list.forEach((i, c) => {
        const xs = t.x.slice(c * (SIDES + 2), c * (SIDES + 2) + SIDES), ys = t.y.slice(c * (SIDES + 2), c * (SIDES + 2) + SIDES);
        const cx = xs.reduce((a, b) => a + b, 0) / SIDES, cy = ys.reduce((a, b) => a + b, 0) / SIDES;
        const r = Math.hypot(xs[0] - cx, ys[0] - cy);
        if (Math.abs(cx - f.x[i]) > 1e-6 || Math.abs(cy - f.y[i]) > 1e-6 || Math.abs(r - anim.r_safe_m) > 1e-6)
          failures.push(`frame ${k}: ${name}: circle ${c} is not r_safe about ${anim.ids[i]}`);
      });
    }
    const begun = anim.losses.filter((l) => typeof l.x_m === 'number' && l.first_s <= f.t_s);
    const marked = ['loss of separations so far', 'near collisions so far'].reduce((m, nm) => {
      const t = drawn.traces.find((d) => d.name === nm);
      return m + (t ? t.x.length : 0);
    }, 0);
    if (marked !== begun.length) failures.push(`frame ${k}: ${marked} losses marked, ${begun.length} had begun`);
    if (!drawn.readout.includes(`${f.conflict.length} in conflict, ${f.losing.length} losing separation, ${begun.length} losses so far`))
      failures.push(`frame ${k}: readout '${drawn.readout}'`);
  }
  if (summary.los_pairs > 0 && !anim.losses.some((l) => typeof l.x_m === 'number')) failures.push('no loss placed in the animation');

  // A loss's row moves the slider to the frame nearest its closest approach.
  if (anim.losses.length) {
    await page.evaluate(() => { document.getElementById('loss-list').open = true; });
    await page.click('#loss-table tbody tr');
    let best = 0;
    anim.frames.forEach((f, k) => { if (Math.abs(f.t_s - anim.losses[0].t_d_min_s) < Math.abs(anim.frames[best].t_s - anim.losses[0].t_d_min_s)) best = k; });
    await page.waitForFunction((k) => window.deconflictReport.drawnFrame === k, best, { timeout: 60000 }).catch(() => {
      failures.push(`clicking the first loss did not show frame ${best}`);
    });
  }

  // Losses per flight hour end at summary.json's.
  const rate = plot('rate-over-time');
  const perHour = trace(rate, 'losses per flight hour so far'), pairs = trace(rate, 'losing pairs so far');
  if (!perHour || !pairs) failures.push('rate plot: missing its traces');
  else {
    const last = perHour.y[perHour.y.length - 1];
    if (summary.flight_hours > 0 && Math.abs(last - summary.los_per_flight_hour) > 1e-3 * Math.max(1, summary.los_per_flight_hour))
      failures.push(`rate plot ends at ${last}, summary.json says ${summary.los_per_flight_hour}`);
    if (pairs.y[pairs.y.length - 1] !== summary.los_pairs) failures.push(`rate plot: ${pairs.y[pairs.y.length - 1]} pairs at the end, summary.json ${summary.los_pairs}`);
  }
  // Arrivals as summary.json counts them.
  if (base.counts[1] !== String(summary.arrived) || base.counts[2] !== String(summary.not_arrived))
    failures.push(`arrival counts ${base.counts.join(' | ')}; summary.json arrived ${summary.arrived}, not ${summary.not_arrived}`);
  const arrivedLine = trace(plot('arrivals-over-time'), 'arrived');
  if (!arrivedLine || arrivedLine.y[arrivedLine.y.length - 1] !== summary.arrived) failures.push('arrivals plot does not end at summary.json\'s arrived');
  const finish = trace(plot('finish-ratio'), 'arrived aircraft');
  if (!finish || finish.x.length !== summary.arrived) failures.push(`finish histogram holds ${finish && finish.x.length} aircraft, ${summary.arrived} arrived`);

  // Against density: one line per strategy, each point the runs' pooled rate.
  const density = plot('rate-by-density');
  const lines = density ? density.traces : [];
  if (lines.length !== options.density) failures.push(`against density: ${lines.length} strategies drawn, expected ${options.density}`);
  for (const t of lines) {
    const runs = data.runs.map((r) => r.summary).filter((m) => m.strategy === t.name && m.workload && m.workload.name === 'flows');
    t.x.forEach((d, i) => {
      const at = runs.filter((m) => m.workload.density_per_km3 === d);
      const los = at.reduce((a, m) => a + m.los_pairs, 0), hours = at.reduce((a, m) => a + m.flight_hours, 0);
      if (!at.length || Math.abs(t.y[i] - los / hours) > 1e-5 * Math.max(1, los / hours))
        failures.push(`against density: ${t.name} at ${d}: ${t.y[i]}, its runs pool to ${los} / ${hours}`);
    });
  }

  await page.screenshot({ path: screenshotPath, fullPage: true });
  const bytes = statSync(pagePath).size;
  console.log(`check_swarm_page: ${anim.ids.length} aircraft drawn of ${anim.traced} traced, ${n} frames, ${base.plots.length} plots, ` +
    `${bytes} bytes, ready in ${loadMs} ms; screenshot ${screenshotPath}`);
});

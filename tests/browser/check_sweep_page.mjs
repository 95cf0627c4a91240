// Opens the page `deconflict report` writes of a sweep or a degrade directory in Debian's chromium (headless, through
// playwright-core) and checks what it must show: every plot drawn by Plotly with data, nothing requested outside
// the file, no console error, and per kind the figures the issue asks for (docs/report.md). Saves a screenshot.
//
// Usage: node check_sweep_page.mjs PAGE.html SCREENSHOT.png --kind sweep|degrade [--summary summary.json]
//        [--replayed INDEX-STRATEGY] [--chromium PATH] [--node-modules DIR]
// --summary: the sweep's summary.json; the page's rates table must show its figures, cell for cell.
// --replayed: the worst encounter replayed with --report; its row must link to that report, which must exist.
// Exit status: 0 pass, 1 fail (the reasons are printed), 2 usage.
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { browserOptions, checkPage, takeBrowserOption } from './page_check.mjs';

const args = process.argv.slice(2);
const positional = [];
const options = { kind: null, summary: null, replayed: null, ...browserOptions() };
for (let i = 0; i < args.length; i++) {
  const taken = takeBrowserOption(args, i, options);
  if (taken >= 0) i = taken;
  else if (args[i] === '--kind') options.kind = args[++i];
  else if (args[i] === '--summary') options.summary = args[++i];
  else if (args[i] === '--replayed') options.replayed = args[++i];
  else positional.push(args[i]);
}
if (positional.length !== 2 || !['sweep', 'degrade'].includes(options.kind)) {
  console.error('usage: node check_sweep_page.mjs PAGE.html SCREENSHOT.png --kind sweep|degrade [--summary FILE] [--replayed I-S]');
  process.exit(2);
}
const [pagePath, screenshotPath] = positional.map((p) => path.resolve(p));

function pct(r) {
  if (!r || typeof r.rate !== 'number') return '\u2013';
  return (100 * r.rate).toFixed(2) + ' % [' + (100 * r.wilson95[0]).toFixed(2) + ', ' + (100 * r.wilson95[1]).toFixed(2) + ']';
}

await checkPage('check_sweep_page', pagePath, options, async (page, failures) => {
  const result = await page.evaluate(() => {
    const plots = Array.from(document.querySelectorAll('.plot')).map((div) => {
      const traces = Array.isArray(div.data) ? div.data : [];
      const lay = div._fullLayout || {};
      return {
        id: div.id, kind: div.dataset.kind, rendered: !!div._fullLayout && !!div.querySelector('.main-svg'),
        traces: traces.map((t) => ({
          type: t.type, mode: t.mode || '', name: String(t.name || ''),
          points: (t.y || []).filter((v) => v !== null && v !== undefined).length,
          errorBars: !!(t.error_y && t.error_y.visible && Array.isArray(t.error_y.array) && t.error_y.array.length),
        })),
        yType: lay.yaxis ? lay.yaxis.type : null, xType: lay.xaxis ? lay.xaxis.type : null,
        vlines: (div.layout.shapes || []).filter((s) => s.type === 'line' && s.x0 === s.x1).map((s) => s.x0),
      };
    });
    const rates = Array.from(document.querySelectorAll('#rates tbody tr')).map((tr) => Array.from(tr.cells).map((c) => c.textContent));
    const worst = Array.from(document.querySelectorAll('#worst tbody tr')).map((tr) => ({
      text: tr.textContent, links: Array.from(tr.querySelectorAll('a')).map((a) => a.getAttribute('href')),
    }));
    const levels = Array.from(document.querySelectorAll('#levels tbody tr')).map((tr) => Array.from(tr.cells).map((c) => c.textContent));
    return { status: window.deconflictReport, plots, rates, worst, levels, footer: document.getElementById('footer').textContent };
  });

  const s = result.status;
  if (s.errors.length) failures.push(`page script errors: ${s.errors.join(' | ')}`);
  if (s.kind !== options.kind) failures.push(`page kind ${s.kind}, expected ${options.kind}`);
  if (s.plots !== result.plots.length) failures.push(`the script drew ${s.plots} of ${result.plots.length} plots`);
  for (const p of result.plots) {
    if (!p.rendered) failures.push(`${p.id}: not rendered by Plotly`);
    if (!p.traces.some((t) => t.points >= 1)) failures.push(`${p.id}: no trace with data`);
  }
  const ofKind = (k) => result.plots.filter((p) => p.kind === k);
  if (/trace\.csv/.test(result.footer)) failures.push(`footer names trace.csv: ${result.footer}`);

  if (options.kind === 'sweep') {
    const summary = JSON.parse(readFileSync(options.summary, 'utf8'));
    const strategies = summary.strategies;
    const fraction = summary.model.r_collision_fraction;
    for (const k of ['loss-rate', 'risk-ratio', 'by-motion', 'by-count']) if (ofKind(k).length !== 1) failures.push(`plot ${k}: expected 1, found ${ofKind(k).length}`);
    for (const k of ['loss-rate', 'by-motion', 'by-count']) {
      for (const p of ofKind(k)) for (const t of p.traces) {
        if (t.type !== 'bar') failures.push(`${p.id}: trace ${t.name} is ${t.type}, expected bars`);
        if (!t.errorBars) failures.push(`${p.id}: trace ${t.name} has no Wilson error bars`);
      }
    }
    const hists = ofKind('histogram');
    if (hists.length !== strategies.length) failures.push(`expected ${strategies.length} d_min histograms, found ${hists.length}`);
    for (const p of hists) {
      if (p.yType !== 'log') failures.push(`${p.id}: count axis is ${p.yType}, expected log`);
      if (!p.vlines.includes(1) || !p.vlines.includes(fraction)) failures.push(`${p.id}: lines at ${p.vlines}, expected r_safe (1) and ${fraction}`);
    }
    if (ofKind('cost').length < 3) failures.push(`expected the manoeuvre-cost histograms, found ${ofKind('cost').length}`);
    const withNone = strategies.includes('none');
    const scatters = ofKind('scatter');
    if (withNone && scatters.length !== strategies.length - 1) failures.push(`expected ${strategies.length - 1} scatters against none, found ${scatters.length}`);
    for (const p of scatters) if (!p.traces.some((t) => t.name === 'y = x')) failures.push(`${p.id}: no diagonal`);
    // The rates table shows summary.json's figures (no second computation).
    for (const sj of summary.per_strategy) {
      const row = result.rates.find((r) => r[0] === sj.strategy);
      if (!row) { failures.push(`rates table: no row for ${sj.strategy}`); continue; }
      if (row[3] !== pct(sj.loss_of_separation)) failures.push(`rates ${sj.strategy}: loss ${row[3]} against summary.json ${pct(sj.loss_of_separation)}`);
      if (withNone && row[5] !== sj.induced_loss_of_separation.count + ' (' + pct(sj.induced_loss_of_separation) + ')')
        failures.push(`rates ${sj.strategy}: induced ${row[5]}`);
      if (withNone && sj.risk_ratio.value !== null && !row[8].startsWith(sj.risk_ratio.value.toFixed(4)))
        failures.push(`rates ${sj.strategy}: risk ratio ${row[8]} against ${sj.risk_ratio.value}`);
    }
    const rows = summary.per_strategy.reduce((n, p) => n + p.worst.length, 0);
    if (result.worst.length !== rows) failures.push(`worst tables: ${result.worst.length} rows, summary.json lists ${rows}`);
    const first = summary.per_strategy[0];
    const w0 = first.worst[0];
    const cmd = `--encounter ${w0.index} --strategy ${first.strategy} --report`;
    if (!result.worst.length || !result.worst[0].text.includes('deconflict replay ') || !result.worst[0].text.includes(cmd))
      failures.push(`first worst row lacks the replay command (${cmd}): ${result.worst[0] && result.worst[0].text}`);
    if (options.replayed) {
      const [index, ...rest] = options.replayed.split('-');
      const row = result.worst.find((r) => r.text.includes(`--encounter ${index} --strategy ${rest.join('-')} `));
      if (!row || row.links.length !== 1) failures.push(`replayed ${options.replayed}: no link in its row`);
      else if (!existsSync(path.resolve(path.dirname(pagePath), row.links[0]))) failures.push(`replayed ${options.replayed}: link ${row.links[0]} leads nowhere`);
    }
  } else {
    const bars = ofKind('degrade');
    if (bars.length !== 1) failures.push(`expected the degrade plot, found ${bars.length}`);
    for (const p of bars) {
      if (p.xType !== 'category') failures.push(`${p.id}: level axis is ${p.xType}, expected categories`);
      for (const t of p.traces) {
        if (t.type !== 'bar' || /lines/.test(t.mode)) failures.push(`${p.id}: trace ${t.name} joins levels with lines (${t.type} ${t.mode})`);
        if (!t.errorBars) failures.push(`${p.id}: trace ${t.name} has no Wilson error bars`);
      }
    }
    const radar = result.levels.find((r) => r[0] === 'radar');
    if (radar && !/\+ 10\.0 per km/.test(radar[2])) failures.push(`radar's position sigma lacks "+10 per km": ${radar[2]}`);
    if (!result.levels.every((r) => /bursts/.test(r[6]))) failures.push('the levels table drops the burst dropouts');
  }

  await page.screenshot({ path: screenshotPath, fullPage: true });
  console.log(`check_sweep_page: ${options.kind}, ${result.plots.length} plots (` +
    result.plots.map((p) => `${p.kind}:${p.traces.length}`).join(' ') + `); screenshot ${screenshotPath}`);
});

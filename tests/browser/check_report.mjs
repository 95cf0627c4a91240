// Opens a deconflict HTML report in Debian's chromium (headless, through playwright-core) and checks that it
// rendered: every plot container holds a Plotly graph with data, the expected plots are there, the browser console
// has no errors and no request left the page. Saves a screenshot.
//
// Usage: node check_report.mjs REPORT.html SCREENSHOT.png [--sections N] [--expect-phases nominal,avoiding,...]
//        [--chromium PATH] [--node-modules DIR]
// --expect-phases: the flown path of the 3-D and x-y plots must have a trace of each of these phases.
// Exit status: 0 pass, 1 fail (the reasons are printed), 2 usage.
import { createRequire } from 'node:module';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const positional = [];
const options = { sections: 1, chromium: process.env.CHROMIUM || '/usr/bin/chromium', modules: null, phases: [] };
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--sections') options.sections = Number(args[++i]);
  else if (args[i] === '--chromium') options.chromium = args[++i];
  else if (args[i] === '--node-modules') options.modules = args[++i];
  else if (args[i] === '--expect-phases') options.phases = args[++i].split(',').filter(Boolean);
  else positional.push(args[i]);
}
if (positional.length !== 2 || !(options.sections >= 1)) {
  console.error('usage: node check_report.mjs REPORT.html SCREENSHOT.png [--sections N] [--expect-phases a,b] [--chromium PATH] [--node-modules DIR]');
  process.exit(2);
}
const [reportPath, screenshotPath] = positional.map((p) => path.resolve(p));

// playwright-core lives in the repository's node_modules, which need not be beside this script's working directory.
const modulesDir = options.modules ? path.resolve(options.modules)
  : path.resolve(path.dirname(new URL(import.meta.url).pathname), '..', '..', 'node_modules');
const require = createRequire(path.join(modulesDir, 'noop.js'));
const { chromium } = require('playwright-core');

const PLOTS_PER_SECTION = ['trajectory-3d', 'plane-xy', 'distance', 'bank', 'elevation-command', 'attitude'];
const failures = [];
const consoleErrors = [];
const outsideRequests = [];

if (!existsSync(reportPath)) {
  console.error(`check_report: ${reportPath}: no such file`);
  process.exit(1);
}
if (!existsSync(options.chromium)) {
  console.error(`check_report: ${options.chromium}: no chromium there (scripts/install-deps.sh installs Debian's chromium)`);
  process.exit(1);
}

const browser = await chromium.launch({
  executablePath: options.chromium,
  headless: true,
  // CI runs as root, where chromium's sandbox cannot start. WebGL (the 3-D plot) runs on SwiftShader, headless.
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
let exitCode = 0;
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 1 });
  page.on('console', (msg) => {
    if (msg.type() === 'error') consoleErrors.push(msg.text());
  });
  page.on('pageerror', (err) => consoleErrors.push(`page error: ${err.message}`));
  // The report must be self-contained: anything but the file itself (and data: URLs) is a failure.
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:') || url.startsWith('blob:')) return route.continue();
    outsideRequests.push(url);
    return route.abort();
  });

  await page.goto(pathToFileURL(reportPath).href, { waitUntil: 'load', timeout: 120000 });
  await page.waitForFunction(() => window.deconflictReport && window.deconflictReport.ready, null, { timeout: 180000 });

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
    return {
      status: window.deconflictReport,
      sections: document.querySelectorAll('section.scenario').length,
      tables: document.querySelectorAll('table').length,
      eventRows: document.querySelectorAll('.events tbody tr').length,
      plots,
    };
  });

  const s = result.status;
  if (s.errors.length) failures.push(`report script errors: ${s.errors.join(' | ')}`);
  if (result.sections !== options.sections) failures.push(`expected ${options.sections} section(s), found ${result.sections}`);
  const expectedPlots = options.sections * PLOTS_PER_SECTION.length;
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
  if (result.eventRows < 2) failures.push(`events table has ${result.eventRows} rows (expected at least start and end)`);
  if (consoleErrors.length) failures.push(`browser console errors: ${consoleErrors.join(' | ')}`);
  if (outsideRequests.length) failures.push(`requests outside the file: ${outsideRequests.join(', ')}`);

  await page.screenshot({ path: screenshotPath, fullPage: true });

  const byKind = result.plots.map((p) => `${p.kind}:${p.traces}`).join(' ');
  console.log(`check_report: ${result.sections} section(s), ${result.plots.length} plots (${byKind}), ${s.traces} traces, ` +
    `${result.eventRows} event rows, ${consoleErrors.length} console errors; screenshot ${screenshotPath}`);
} catch (e) {
  failures.push(`browser check failed: ${e && e.stack ? e.stack : e}`);
} finally {
  await browser.close();
}
if (failures.length) {
  console.error('check_report: FAIL\n  ' + failures.join('\n  '));
  exitCode = 1;
} else {
  console.log('check_report: PASS');
}
process.exit(exitCode);

// What the browser checks of deconflict's pages share (check_report.mjs, check_sweep_page.mjs, check_swarm_page.mjs):
// Debian's chromium headless through playwright-core (from the repository's node_modules), the page opened from its
// file with every request outside it refused, the page script's status (window.deconflictReport, web/page.js)
// awaited, console errors and outside requests as failures, and the verdict printed as NAME: PASS or NAME: FAIL
// with the reasons. Exit status 0 pass, 1 fail.
import { createRequire } from 'node:module';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

/// The options every check takes: --chromium PATH (default $CHROMIUM or /usr/bin/chromium), --node-modules DIR.
export function browserOptions() {
  return { chromium: process.env.CHROMIUM || '/usr/bin/chromium', modules: null };
}

/// Reads args[i] (and its value) into options when it is one of browserOptions'; returns the index of the last
/// argument taken, or -1 when args[i] is not one.
export function takeBrowserOption(args, i, options) {
  if (args[i] === '--chromium') { options.chromium = args[i + 1]; return i + 1; }
  if (args[i] === '--node-modules') { options.modules = args[i + 1]; return i + 1; }
  return -1;
}

/// Opens pagePath and awaits its script's readiness, then calls check(page, failures, { loadMs }) (loadMs: from the
/// start of loading to the status's ready), then prints the verdict and exits.
export async function checkPage(name, pagePath, options, check) {
  for (const [file, what] of [[pagePath, 'page'], [options.chromium, 'chromium (scripts/install-deps.sh installs Debian\'s chromium)']]) {
    if (!existsSync(file)) {
      console.error(`${name}: ${file}: no ${what} there`);
      process.exit(1);
    }
  }
  // playwright-core lives in the repository's node_modules, which need not be beside the working directory.
  const modulesDir = options.modules ? path.resolve(options.modules)
    : path.resolve(path.dirname(new URL(import.meta.url).pathname), '..', '..', 'node_modules');
  const require = createRequire(path.join(modulesDir, 'noop.js'));
  const { chromium } = require('playwright-core');
  const failures = [];
  const consoleErrors = [];
  const outsideRequests = [];
  const browser = await chromium.launch({
    executablePath: options.chromium,
    headless: true,
    // CI runs as root, where chromium's sandbox cannot start. WebGL runs on SwiftShader, headless.
    args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 1 });
    page.on('console', (msg) => { if (msg.type() === 'error') consoleErrors.push(msg.text()); });
    page.on('pageerror', (err) => consoleErrors.push(`page error: ${err.message}`));
    // The page must be self-contained: anything but the file itself (and data: and blob: URLs) is a failure.
    await page.route('**/*', (route) => {
      const url = route.request().url();
      if (url.startsWith('file:') || url.startsWith('data:') || url.startsWith('blob:')) return route.continue();
      outsideRequests.push(url);
      return route.abort();
    });
    const started = Date.now();
    await page.goto(pathToFileURL(pagePath).href, { waitUntil: 'load', timeout: 120000 });
    await page.waitForFunction(() => window.deconflictReport && window.deconflictReport.ready, null, { timeout: 180000 });
    await check(page, failures, { loadMs: Date.now() - started });
  } catch (e) {
    failures.push(`browser check failed: ${e && e.stack ? e.stack : e}`);
  } finally {
    await browser.close();
  }
  if (consoleErrors.length) failures.push(`browser console errors: ${consoleErrors.join(' | ')}`);
  if (outsideRequests.length) failures.push(`requests outside the file: ${outsideRequests.join(', ')}`);
  if (failures.length) {
    console.error(`${name}: FAIL\n  ` + failures.join('\n  '));
    process.exit(1);
  }
  console.log(`${name}: PASS`);
  process.exit(0);
}

# Sourced by the browser tests' scripts (with $src, the source directory): skips the test (exit 77) when
# node_modules is absent, i.e. scripts/install-deps.sh has not run npm ci; fails without node; sets $node_bin.
if [ ! -d "$src/node_modules/playwright-core" ] || [ ! -f "$src/node_modules/plotly.js-dist-min/plotly.min.js" ]; then
  echo "SKIP: $src/node_modules is absent (playwright-core, plotly.js-dist-min); run scripts/install-deps.sh, or npm ci, and reconfigure"
  exit 77
fi
node_bin=${NODE:-node}
command -v "$node_bin" >/dev/null || { echo "FAIL: node not found (scripts/install-deps.sh installs nodejs)"; exit 1; }

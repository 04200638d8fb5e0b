#!/usr/bin/env node
// A page as a reader meets it, in a real headless Chromium driven over the DevTools protocol
// (on a pipe: no extra packages). Opens PAGE, fails on any console error or uncaught exception,
// saves OUT/NAME.png of the whole page; with --expect-3d also checks that the 3-D view's canvas
// (#hand3d) drew something other than its background, drags across it, checks the picture
// changed, checks that no two of its labels cover each other (before and after the drag), ticks
// the splats box where there is one and checks the picture changed again, and saves
// OUT/NAME-3d-before.png, OUT/NAME-3d-after.png (and OUT/NAME-3d-splats.png).
//
//   node scripts/browser_check.js PAGE.html OUT NAME [--expect-3d]
//
// Prints one JSON line (errors, page size, canvas pixels drawn and changed); exit 0 when every
// check passed, 1 otherwise, 2 on a usage error. $CHROMIUM names the browser (default chromium).
'use strict';
const fs = require('fs');
const path = require('path');
const { launch, sleep } = require('./cdp');

const args = process.argv.slice(2);
const expect3d = args.includes('--expect-3d');
const [page, outDir, name] = args.filter((a) => !a.startsWith('--'));
if (!page || !outDir || !name) {
  console.error('usage: browser_check.js PAGE.html OUT NAME [--expect-3d]');
  process.exit(2);
}
if (!fs.existsSync(page)) {
  console.error(`browser_check.js: no such page: ${page}`);
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const browser = launch();

async function main() {
  const tab = await browser.newPage();
  const errors = tab.errors;
  const started = Date.now();
  const loaded = await tab.navigate('file://' + path.resolve(page));
  const loadMs = Date.now() - started;
  await sleep(500);
  const s = tab.s;
  const evaluate = tab.evaluate;
  const shot = (file, clip) => tab.shot(path.join(outDir, file), clip);
  const report = { page, bytes: fs.statSync(page).size, load_ms: loadMs, errors };
  if (!loaded) errors.push('the page did not finish loading in 20 s');
  await shot(`${name}.png`);
  if (expect3d) {
    const found = await evaluate(`(() => {
      const c = document.getElementById('hand3d');
      if (c) c.scrollIntoView({block: 'center'});
      return !!c;
    })()`);
    if (!found) {
      errors.push('no 3-D canvas (#hand3d) on the page');
    } else {
      await sleep(300);
      // Pixels that differ from the background (white), and the picture kept for comparison.
      const sample = `(() => {
        const c = document.getElementById('hand3d');
        const t = document.createElement('canvas');
        t.width = c.width; t.height = c.height;
        const g = t.getContext('2d');
        g.drawImage(c, 0, 0);
        const d = g.getImageData(0, 0, t.width, t.height).data;
        let drawn = 0, changed = 0;
        const before = window.__handBefore;
        for (let i = 0; i < d.length; i += 4) {
          if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) drawn++;
          if (before && (Math.abs(d[i] - before[i]) + Math.abs(d[i + 1] - before[i + 1]) + Math.abs(d[i + 2] - before[i + 2]) > 30)) changed++;
        }
        window.__handBefore = d;
        return {drawn, changed, pixels: d.length / 4};
      })()`;
      // Viewport coordinates for the mouse; the screenshot's clip is in page coordinates.
      const rect2 = await evaluate(`(() => { const r = document.getElementById('hand3d').getBoundingClientRect(); return {x: r.left, y: r.top, width: r.width, height: r.height, sx: window.scrollX, sy: window.scrollY}; })()`);
      const clip = { x: rect2.x + rect2.sx, y: rect2.y + rect2.sy, width: rect2.width, height: rect2.height };
      const first = await evaluate(sample);
      // Pairs of shown labels whose boxes intersect: each must stay readable.
      const overlapping = `(() => {
        const r = Array.from(document.querySelectorAll('.hand3d-label'))
          .filter((e) => e.style.display !== 'none').map((e) => e.getBoundingClientRect());
        let n = 0;
        for (let i = 0; i < r.length; i++) for (let j = i + 1; j < r.length; j++) {
          if (r[i].left < r[j].right - 0.5 && r[j].left < r[i].right - 0.5 &&
              r[i].top < r[j].bottom - 0.5 && r[j].top < r[i].bottom - 0.5) n++;
        }
        return n;
      })()`;
      const overlaps = { before: await evaluate(overlapping) };
      await shot(`${name}-3d-before.png`, clip);
      const cx = rect2.x + rect2.width / 2, cy = rect2.y + rect2.height / 2;
      await s('Input.dispatchMouseEvent', { type: 'mouseMoved', x: cx, y: cy });
      await s('Input.dispatchMouseEvent', { type: 'mousePressed', x: cx, y: cy, button: 'left', buttons: 1, clickCount: 1 });
      for (let k = 1; k <= 10; k++) {
        await s('Input.dispatchMouseEvent', { type: 'mouseMoved', x: cx + 16 * k, y: cy + 4 * k, button: 'left', buttons: 1 });
        await sleep(20);
      }
      await s('Input.dispatchMouseEvent', { type: 'mouseReleased', x: cx + 160, y: cy + 40, button: 'left', buttons: 0, clickCount: 1 });
      await sleep(400);
      const second = await evaluate(sample);
      overlaps.after = await evaluate(overlapping);
      await shot(`${name}-3d-after.png`, clip);
      report.canvas = { pixels: first.pixels, drawn: first.drawn, changed_by_drag: second.changed };
      // The splats, where the page offers them: tick the box, let them load and sort.
      const offered = await evaluate(`(() => { const t = document.getElementById('hand3d-splats');
        return !!t && t.parentElement.style.display !== 'none'; })()`);
      if (offered) {
        await evaluate(`document.getElementById('hand3d-splats').click()`);
        await sleep(2500);
        const third = await evaluate(sample);
        await shot(`${name}-3d-splats.png`, clip);
        report.canvas.changed_by_splats = third.changed;
        if (third.changed < 0.001 * first.pixels) errors.push(`ticking splats changed nothing (${third.changed} pixels)`);
      }
      report.labels = await evaluate(`document.querySelectorAll('.hand3d-label').length`);
      report.labels_overlapping = Math.max(overlaps.before, overlaps.after);
      if (report.labels_overlapping > 0) {
        errors.push(`${report.labels_overlapping} pairs of the 3-D view's labels cover each other`);
      }
      if (first.drawn < 0.002 * first.pixels) errors.push(`the 3-D canvas is blank (${first.drawn} pixels drawn)`);
      if (second.changed < 0.001 * first.pixels) errors.push(`dragging did not turn the hand (${second.changed} pixels changed)`);
    }
  }
  console.log(JSON.stringify(report));
  return errors.length === 0;
}

const timer = setTimeout(() => { console.error('browser_check.js: timed out'); browser.kill(); process.exit(1); }, 60000);
main().then((ok) => {
  clearTimeout(timer);
  browser.close();
  process.exit(ok ? 0 : 1);
}, (e) => {
  clearTimeout(timer);
  console.error('browser_check.js: ' + e.message);
  browser.close();
  process.exit(1);
});

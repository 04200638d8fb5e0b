#!/usr/bin/env node
// `handsplatter serve` as a therapist meets it, in a real headless Chromium (scripts/cdp.js):
// signs in, adds a patient whose name is an HTML injection, uploads the first capture's photos
// through the page's own file input, follows the progress until the angle table shows, opens the
// report, uploads a second visit, and checks the patient page's trend plot and change table;
// on a phone's width too. Every page must be free of console errors and exceptions, and the
// name must show as text (no element made of it, no script run).
//
//   node scripts/serve_e2e.js BASE_URL OUT USER PASSWORD PHOTOS_1 PHOTOS_2
//
// Saves OUT/serve-*.png; prints one JSON line; exit 0 when every check passed, 1 otherwise.
'use strict';
const fs = require('fs');
const path = require('path');
const { launch, sleep } = require('./cdp');

const [base, outDir, user, password, photos1, photos2] = process.argv.slice(2);
if (!photos2) {
  console.error('usage: serve_e2e.js BASE_URL OUT USER PASSWORD PHOTOS_1 PHOTOS_2');
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const browser = launch({ width: 1100, height: 900 });
const shotPath = (name) => path.join(outDir, `serve-${name}.png`);
const filesOf = (dir) => fs.readdirSync(dir).filter((f) => /\.(png|jpe?g)$/i.test(f)).sort().map((f) => path.resolve(dir, f));
const js = JSON.stringify;

async function main() {
  const report = { checks: [] };
  const page = await browser.newPage();
  const check = (what, ok) => { report.checks.push({ what, ok: !!ok }); if (!ok) page.errors.push('failed: ' + what); };
  const fill = (selector, value) => page.evaluate(`(() => { const e = document.querySelector(${js(selector)}); e.value = ${js(value)}; return true; })()`);
  const submit = (selector) => page.waitForLoad(() => page.evaluate(`document.querySelector(${js(selector)}).requestSubmit()`), 120000);

  await page.navigate(base + '/');
  check('an unsigned visitor is sent to the sign-in page', (await page.evaluate('location.pathname')) === '/login');
  await page.shot(shotPath('login'));
  await fill('input[name=user]', user);
  await fill('input[name=password]', password);
  await submit('form');
  check('signing in leads to the patients', (await page.evaluate('document.querySelector("h1").textContent')) === 'Patients');

  const evil = '<img src=x onerror="window.__owned=1"><script>window.__owned=2</script>';
  await fill('input[name=clinic_id]', 'E2E-001');
  await fill('input[name=name]', evil);
  await submit('form.card');
  check('the patient page opens', /^\/patients\/\d+$/.test(await page.evaluate('location.pathname')));
  const patientUrl = await page.evaluate('location.href');
  check('the name shows as text', (await page.evaluate('document.querySelector("h1 small").textContent')) === evil);
  check('no element was made of the name', (await page.evaluate('document.querySelectorAll("main img, main h1 script").length')) === 0);

  const visit = async (date, dir, name) => {
    await page.navigate(patientUrl);
    await fill('input[name=date]', date);
    await fill('textarea[name=note]', 'e2e ' + name + ' <b>bold?</b>');
    await page.setFiles('input[name=photos]', filesOf(dir));
    await submit('#new-visit');
    check(`${name}: the visit page opens`, /^\/visits\/\d+$/.test(await page.evaluate('location.pathname')));
    await sleep(1500);
    await page.shot(shotPath(`${name}-progress`));
    const progressed = await page.evaluate('!!document.getElementById("progress") || !!document.querySelector("table.angles")');
    check(`${name}: the page shows the progress or the result`, progressed);
    const done = await page.waitFor('!!document.querySelector("table.angles") || !!document.querySelector("p.error")', 300000);
    check(`${name}: the measurement finished within 5 minutes`, done);
    check(`${name}: the angle table has 14 joints`, (await page.evaluate('document.querySelectorAll("table.angles tbody tr").length')) === 14);
    await page.shot(shotPath(`${name}-result`));
    return page.evaluate('location.href');
  };
  const first = await visit('2026-11-02', photos1, 'visit1');
  await page.navigate(first + '/report');
  await sleep(1000);
  check('the report opens from the visit', (await page.evaluate('!!document.getElementById("hand3d")')));
  await page.shot(shotPath('report'));
  await visit('2026-12-07', photos2, 'visit2');

  await page.navigate(patientUrl);
  check('the trend plot has a panel per joint', (await page.evaluate('document.querySelectorAll("svg.trend").length')) === 14);
  check('the change table has a row per joint', (await page.evaluate('document.querySelectorAll("table.change tbody tr").length')) === 14);
  check('the visits are listed', (await page.evaluate('document.querySelectorAll("input[name=visit]").length')) === 2);
  await page.shot(shotPath('patient'));
  await page.resize(390, 844, true);
  await sleep(300);
  check('on a phone the page is no wider than the screen', (await page.evaluate('document.documentElement.scrollWidth')) <= 400);
  await page.shot(shotPath('patient-phone'));
  check('no script of the name ran', (await page.evaluate('window.__owned === undefined')));
  report.errors = page.errors;
  console.log(JSON.stringify(report));
  return page.errors.length === 0;
}

const timer = setTimeout(() => { console.error('serve_e2e.js: timed out'); browser.kill(); process.exit(1); }, 900000);
main().then((ok) => { clearTimeout(timer); browser.close(); process.exit(ok ? 0 : 1); },
  (e) => { clearTimeout(timer); console.error('serve_e2e.js: ' + e.message); browser.close(); process.exit(1); });

// Debian's Chromium, headless, driven over the DevTools protocol on a pipe (no extra packages):
// the one driver of the project's browser checks (browser_check.js, serve_e2e.js).
//
//   const { launch } = require('./cdp');
//   const browser = launch();                  // $CHROMIUM names the browser (default chromium)
//   const page = await browser.newPage();      // console errors and exceptions land in page.errors
//   await page.navigate(url);                  // waits for the load event
//   await page.evaluate('document.title');     // by value, promises awaited
//   await page.shot('out.png');                // the whole page; or a clip {x, y, width, height}
//   browser.close();
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function launch({ width = 1280, height = 1000 } = {}) {
  const browser = spawn(process.env.CHROMIUM || 'chromium', [
    '--headless=new', '--no-sandbox', '--remote-debugging-pipe', '--no-first-run',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--allow-file-access-from-files',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    `--window-size=${width},${height}`, 'about:blank',
  ], { stdio: ['ignore', 'ignore', 'ignore', 'pipe', 'pipe'] });
  const toBrowser = browser.stdio[3];
  const fromBrowser = browser.stdio[4];
  let nextId = 1;
  const pending = new Map();
  const listeners = [];
  let buffer = Buffer.alloc(0);
  fromBrowser.on('data', (chunk) => {
    buffer = Buffer.concat([buffer, chunk]);
    for (let end = buffer.indexOf(0); end >= 0; end = buffer.indexOf(0)) {
      const message = JSON.parse(buffer.subarray(0, end).toString('utf8'));
      buffer = buffer.subarray(end + 1);
      if (message.id && pending.has(message.id)) {
        const { resolve, reject } = pending.get(message.id);
        pending.delete(message.id);
        if (message.error) reject(new Error(JSON.stringify(message.error)));
        else resolve(message.result);
      } else if (message.method) {
        listeners.forEach((l) => l(message));
      }
    }
  });
  function send(method, params = {}, sessionId) {
    const id = nextId++;
    const message = { id, method, params };
    if (sessionId) message.sessionId = sessionId;
    toBrowser.write(JSON.stringify(message) + '\0');
    return new Promise((resolve, reject) => pending.set(id, { resolve, reject }));
  }

  async function newPage() {
    const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
    const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
    const s = (method, params) => send(method, params, sessionId);
    const errors = [];
    let loads = 0;
    listeners.push((m) => {
      if (m.sessionId !== sessionId) return;
      if (m.method === 'Runtime.exceptionThrown') {
        errors.push('exception: ' + (m.params.exceptionDetails.exception?.description || m.params.exceptionDetails.text));
      } else if (m.method === 'Runtime.consoleAPICalled' && m.params.type === 'error') {
        errors.push('console.error: ' + m.params.args.map((a) => a.value ?? a.description).join(' '));
      } else if (m.method === 'Log.entryAdded' && m.params.entry.level === 'error') {
        errors.push('log: ' + m.params.entry.text + (m.params.entry.url ? ' (' + m.params.entry.url + ')' : ''));
      } else if (m.method === 'Page.loadEventFired') {
        loads++;
      }
    });
    await s('Runtime.enable');
    await s('Log.enable');
    await s('Page.enable');
    await s('Emulation.setDeviceMetricsOverride', { width, height, deviceScaleFactor: 1, mobile: false });
    const page = {
      s,
      errors,
      // Resolves once a load event newer than the call has fired (false after timeoutMs).
      async waitForLoad(trigger, timeoutMs = 20000) {
        const before = loads;
        await trigger();
        const started = Date.now();
        while (loads === before && Date.now() - started < timeoutMs) await sleep(50);
        return loads !== before;
      },
      navigate(url, timeoutMs) { return page.waitForLoad(() => s('Page.navigate', { url }), timeoutMs); },
      async evaluate(expression) {
        const r = await s('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true });
        if (r.exceptionDetails) throw new Error('evaluating ' + expression.slice(0, 80) + ': ' + r.exceptionDetails.text);
        return r.result.value;
      },
      async waitFor(expression, timeoutMs) {
        const started = Date.now();
        while (Date.now() - started < timeoutMs) {
          try { if (await page.evaluate(expression)) return true; } catch (e) { /* navigating */ }
          await sleep(250);
        }
        return false;
      },
      // Gives a file input (a CSS selector) these files, as a user's choice in the dialog would.
      async setFiles(selector, files) {
        const { result } = await s('Runtime.evaluate', { expression: `document.querySelector(${JSON.stringify(selector)})` });
        if (!result.objectId) throw new Error('no element ' + selector);
        await s('DOM.setFileInputFiles', { files, objectId: result.objectId });
      },
      async resize(w, h, mobile = false) {
        await s('Emulation.setDeviceMetricsOverride', { width: w, height: h, deviceScaleFactor: 1, mobile });
      },
      // A page that is loading itself again (a script's reload) has no size for a moment: try
      // again a few times before giving up.
      async shot(file, clip) {
        const params = { format: 'png', captureBeyondViewport: !clip };
        if (clip) params.clip = { ...clip, scale: 1 };
        for (let attempt = 1; ; attempt++) {
          try {
            const { data } = await s('Page.captureScreenshot', params);
            fs.writeFileSync(file, Buffer.from(data, 'base64'));
            return;
          } catch (e) {
            if (attempt >= 20 || !/0 width|0 height/.test(e.message)) throw e;
            await sleep(250);
          }
        }
      },
    };
    return page;
  }

  return { send, newPage, close: () => browser.kill(), kill: () => browser.kill('SIGKILL') };
}

module.exports = { launch, sleep };

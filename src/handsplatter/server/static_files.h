// The two files every page of `handsplatter serve` loads, compiled in so that the binary is the
// whole server. Scripts are only ever served from here (the pages' Content-Security-Policy
// allows no inline script), which is what keeps a patient name or note from ever running as
// code even if escaping were missed somewhere.
#pragma once

#include <string_view>

namespace hs::server {

inline constexpr std::string_view kStyleCss = R"css(
:root { --ink: #1d2a33; --muted: #5b6b75; --line: #d5dde2; --accent: #0b6e8a; --bad: #a3261b; --good: #1f7a3a; }
* { box-sizing: border-box; }
body { margin: 0; font: 16px/1.45 system-ui, sans-serif; color: var(--ink); background: #f6f8f9; }
header { display: flex; flex-wrap: wrap; align-items: center; gap: 1rem; padding: .6rem 1rem; background: #fff;
         border-bottom: 1px solid var(--line); }
header .brand { font-weight: 700; color: var(--accent); text-decoration: none; font-size: 1.1rem; }
nav { display: flex; flex-wrap: wrap; gap: .9rem; align-items: center; margin-left: auto; }
nav a { color: var(--ink); }
main { max-width: 980px; margin: 0 auto; padding: 1rem; }
h1 small { color: var(--muted); font-weight: 400; font-size: 1rem; }
table { border-collapse: collapse; width: 100%; background: #fff; margin: .5rem 0 1rem; }
th, td { text-align: left; padding: .35rem .5rem; border-bottom: 1px solid var(--line); vertical-align: top; }
th { font-size: .85rem; color: var(--muted); font-weight: 600; }
.card { display: grid; gap: .6rem; max-width: 34rem; background: #fff; padding: 1rem; border: 1px solid var(--line);
        border-radius: 6px; }
label { display: grid; gap: .2rem; font-size: .9rem; color: var(--muted); }
input, select, textarea, button { font: inherit; padding: .4rem; }
button, .button { background: var(--accent); color: #fff; border: 0; border-radius: 4px; padding: .5rem .9rem;
                  cursor: pointer; text-decoration: none; display: inline-block; }
form.inline { display: inline; }
form.inline button { background: none; color: var(--accent); padding: 0; }
form.danger button { background: var(--bad); }
.error { color: var(--bad); font-weight: 600; }
.ok { color: var(--good); }
.status.failed { color: var(--bad); }
.status.done { color: var(--good); }
tr.changed td { font-weight: 600; }
span.qc { font-size: .75rem; color: var(--muted); font-weight: 400; }
progress { width: 100%; height: 1.2rem; }
figure { margin: 0 0 1rem; background: #fff; border: 1px solid var(--line); padding: .5rem; }
figcaption { font-size: .85rem; color: var(--muted); }
.trends { display: grid; grid-template-columns: repeat(3, 1fr); gap: .25rem; max-width: 760px; }
svg.trend { width: 100%; height: auto; }
svg.trend .frame { fill: #fbfcfd; stroke: var(--line); }
svg.trend .grid { stroke: var(--line); stroke-dasharray: 2 3; }
svg.trend .panel { font-size: 14px; font-weight: 600; fill: var(--ink); }
svg.trend .tick, svg.trend .date { font-size: 11px; fill: var(--muted); text-anchor: end; }
svg.trend .date { text-anchor: start; }
svg.trend .date.end { text-anchor: end; }
svg.trend .interval { stroke: var(--accent); stroke-width: 2; opacity: .45; }
svg.trend .angle { fill: var(--accent); }
svg.trend .line { fill: none; stroke: var(--accent); stroke-width: 1.2; }
ul.uploads { columns: 2; font-size: .85rem; }
@media (max-width: 600px) { .trends { grid-template-columns: repeat(2, 1fr); } .trend-gap { display: none; }
  ul.uploads { columns: 1; } th, td { padding: .3rem .25rem; font-size: .9rem; } }
)css";

inline constexpr std::string_view kAppJs = R"js('use strict';
// Follows a measurement on its visit's page: stage, share done and the wait, every two seconds,
// until it has finished; then the page is loaded again to show the result.
(function () {
  const box = document.getElementById('progress');
  if (!box) return;
  const id = box.dataset.visit;
  const stage = box.querySelector('.stage');
  const bar = box.querySelector('progress');
  const wait = box.querySelector('.wait');
  function minutes(s) { return s < 90 ? 'about ' + Math.max(1, Math.round(s)) + ' s' : 'about ' + Math.round(s / 60) + ' min'; }
  async function poll() {
    try {
      const r = await fetch('/visits/' + encodeURIComponent(id) + '/status', { credentials: 'same-origin' });
      if (r.ok) {
        const s = await r.json();
        if (s.status === 'done' || s.status === 'failed') { window.location.reload(); return; }
        stage.textContent = s.status === 'queued' ? 'waiting: ' + s.ahead + ' ahead in the queue' : 'measuring: ' + s.stage;
        bar.value = s.percent;
        wait.textContent = 'ready in ' + minutes(s.wait_s);
      }
    } catch (e) { /* the server restarting: try again */ }
    setTimeout(poll, 2000);
  }
  poll();
})();
)js";

}  // namespace hs::server

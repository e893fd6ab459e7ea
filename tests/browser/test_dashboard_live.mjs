// A realtime platoon with `platoon run --dashboard`, watched in headless
// Chromium: every vehicle and link on the page, the page's numbers equal to
// the recorder's files for the step they show, an injection from the page
// that changes the link's profile column and shows the ack, refusals without
// the token or from another origin, and the run's offline report.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import {env, launchBrowser, platoon, tempDir, readCsv, screenshot} from './support.mjs';

const scenario = 'tests/browser/data/browser-live.textproto';
const out = tempDir('browser-live');
let run, browser, page, url, token, origin;
let seenVehicles, seenLinks, injected, snapshot;
const pageErrors = [];

before(async () => {
  run = platoon(['run', scenario, '--out', out, '--domain', '221', '--no-progress',
                 '--dashboard', '0']);
  const m = await run.waitFor(/dashboard: (http:\/\/127\.0\.0\.1:(\d+)\/#token=([0-9a-f]+))/);
  [, url, , token] = m;
  origin = new URL(url).origin;
  browser = await launchBrowser();
  page = await browser.newPage();
  await page.setViewport({width: 1400, height: 1000});
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.__dash && window.__dash.ready && window.__dash.frames > 10,
                             {timeout: 20000});
  snapshot = await (await fetch(origin + '/api/snapshot')).json();
});

after(async () => {
  if (browser) { await browser.close(); browser.cleanup(); }
  if (run && run.exitCode === null) run.kill('SIGTERM');
});

test('the page shows every vehicle and every link', async () => {
  await page.waitForFunction((n) => document.querySelectorAll('#vehicles tbody tr').length === n,
                             {timeout: 10000}, 5);
  const vehicles = await page.$$eval('#vehicles tbody tr', (rows) => rows.map((r) => +r.dataset.vehicle));
  assert.deepEqual(vehicles, [0, 1, 2, 3, 4]);
  // APLF with 5 vehicles: every follower hears every vehicle ahead but its
  // predecessor (radar) over V2V.
  const links = await page.$$eval('#links tbody tr', (rows) => rows.map((r) => r.dataset.sender + '->' + r.dataset.receiver));
  const expected = snapshot.links.sender.map((s, i) => s + '->' + snapshot.links.receiver[i]).sort();
  assert.equal(expected.length, 6);
  assert.deepEqual([...links].sort(), expected);
  const charts = await page.evaluate(() => ['e', 'v', 'a', 'u'].map((k) => {
    const c = window.Chart.getChart('chart-' + k);
    return c.data.datasets.map((d) => d.label + ':' + (d.data.length > 0));
  }));
  for (const c of charts) assert.deepEqual(c, ['vehicle 1:true', 'vehicle 2:true', 'vehicle 3:true', 'vehicle 4:true']);
  await screenshot(page, 'live');
});

test('the numbers on the page for a step are the recorder\'s', async () => {
  // One evaluate: the tables cannot change while they are read.
  const seen = await page.evaluate(() => ({
    vehicles: [...document.querySelectorAll('#vehicles tbody tr')].map((tr) => ({
      vehicle: tr.dataset.vehicle, step: tr.dataset.step,
      cells: Object.fromEntries([...tr.cells].map((td) => [td.dataset.field, td.textContent])),
    })),
    links: [...document.querySelectorAll('#links tbody tr')].map((tr) => ({
      sender: tr.dataset.sender, receiver: tr.dataset.receiver, step: tr.dataset.step,
      cells: Object.fromEntries([...tr.cells].map((td) => [td.dataset.field, td.textContent])),
    })),
  }));
  seenVehicles = seen.vehicles;
  seenLinks = seen.links;
  assert.ok(seenVehicles.every((v) => +v.step > 0), 'the page shows states of running steps');
  assert.ok(seenLinks.every((l) => +l.step > 0), 'the page shows link events of running steps');
});

test('injecting from the page shows the emulator\'s ack', async () => {
  await page.select('#inject-scope', 'link');
  await page.$eval('#inject-sender', (e) => { e.value = '0'; });
  await page.$eval('#inject-receiver', (e) => { e.value = '3'; });
  await page.select('#inject-profile', 'high-base.textproto');
  await page.click('#inject-send');
  await page.waitForSelector('#inject-result.accepted', {timeout: 15000});
  const text = await page.$eval('#inject-result', (e) => e.textContent);
  const m = /profile (\d+) from step (\d+) on 1 link/.exec(text);
  assert.ok(m, text);
  injected = {profile: +m[1], step: +m[2]};
  await page.waitForFunction(() => [...document.querySelectorAll('#events li')].some((li) => li.dataset.kind === 'ack'),
                             {timeout: 5000});
  await screenshot(page, 'inject');
});

test('a request without the token is refused, and so is another origin', async () => {
  // The page itself, its token removed from this tab.
  await page.evaluate(() => sessionStorage.removeItem('platoon-token'));
  await page.reload();
  await page.waitForFunction(() => window.__dash && window.__dash.ready, {timeout: 10000});
  await page.select('#inject-profile', 'high-base.textproto');
  await page.click('#inject-send');
  await page.waitForSelector('#inject-result.refused', {timeout: 5000});
  const shown = await page.$eval('#inject-result', (e) => [e.dataset.status, e.textContent]);
  assert.equal(shown[0], '403');
  assert.match(shown[1], /no X-Platoon-Token header/);
  await screenshot(page, 'refused');
  // Another origin, even with the token: the Origin check refuses it.
  const status = await new Promise((resolve, reject) => {
    const req = http.request(origin + '/api/inject', {
      method: 'POST',
      headers: {'Origin': 'http://evil.example', 'X-Platoon-Token': token, 'Content-Type': 'application/json'},
    }, (res) => { res.resume(); resolve(res.statusCode); });
    req.on('error', reject);
    req.end(JSON.stringify({profile: 'high-base.textproto', target: {scope: 'all'}}));
  });
  assert.equal(status, 403);
  // A page of another origin in the same browser: the custom header needs a
  // CORS preflight the dashboard never grants, so nothing is sent.
  const other = await browser.newPage();
  await other.goto('data:text/html,<p>elsewhere</p>');
  const outcome = await other.evaluate(async (target, t) => {
    try {
      await fetch(target, {method: 'POST', headers: {'X-Platoon-Token': t}, body: '{}'});
      return 'sent';
    } catch (e) {
      return 'blocked';
    }
  }, origin + '/api/inject', token);
  assert.equal(outcome, 'blocked');
  await other.close();
  // A bad request gets 400 with the reason.
  const bad = await fetch(origin + '/api/inject', {
    method: 'POST', headers: {'X-Platoon-Token': token},
    body: JSON.stringify({profile: 'high-base.textproto', target: {scope: 'link', sender: 0, receiver: 99}}),
  });
  assert.equal(bad.status, 400);
  assert.match((await bad.json()).error, /99/);
});

test('after the run: the page\'s numbers, and the injected link\'s profile column, in the files', async () => {
  const {code} = await run.exited;
  assert.equal(code, 0, run.output);
  const states = readCsv(path.join(out, 'states.csv'));
  const links = readCsv(path.join(out, 'links.csv'));
  const state = (step, vehicle) => states.find((r) => r.step === String(step) && r.vehicle === String(vehicle));
  const gap = 50;
  for (const v of seenVehicles) {
    const r = state(v.step, v.vehicle);
    assert.ok(r, 'states.csv has vehicle ' + v.vehicle + ' at step ' + v.step);
    for (const [field, col] of [['x', 'x'], ['v', 'v'], ['a', 'a'], ['u', 'u']])
      assert.equal(v.cells[field], Number(r[col]).toFixed(3), field + ' of vehicle ' + v.vehicle + ' step ' + v.step);
    if (+v.vehicle > 0) {
      const ahead = state(v.step, +v.vehicle - 1);
      assert.equal(v.cells.e, (Number(ahead.x) - Number(r.x) - gap).toFixed(3));
    }
  }
  for (const l of seenLinks) {
    const rows = links.filter((r) => r.sender === l.sender && r.receiver === l.receiver && +r.step <= +l.step);
    const r = rows.find((x) => x.step === l.step);
    assert.ok(r, 'links.csv has ' + l.sender + '->' + l.receiver + ' at step ' + l.step);
    assert.equal(l.cells.distance_m, Number(r.distance_m).toFixed(2));
    assert.equal(l.cells.outcome, r.outcome);
    assert.equal(l.cells.reason, r.reason);
    assert.equal(l.cells.ipg_state, r.ipg_state);
    assert.equal(l.cells.itt_ms, r.itt_ms);
    assert.equal(l.cells.profile_id, r.profile);
    const sent = rows.filter((x) => x.outcome !== 'absent');
    const pdr = sent.filter((x) => x.outcome === 'delivered').length / sent.length;
    assert.equal(l.cells.pdr, pdr.toFixed(3), 'whole-run PDR of ' + l.sender + '->' + l.receiver);
    assert.equal(l.cells.tx, String(rows.length));
  }
  // The injected link runs the new profile from its effective step, the
  // others never do.
  for (const r of links) {
    const target = r.sender === '0' && r.receiver === '3';
    const expected = target && +r.step >= injected.step ? String(injected.profile) : '0';
    assert.equal(r.profile, expected, 'profile of ' + r.sender + '->' + r.receiver + ' at step ' + r.step);
  }
  assert.ok(links.some((r) => r.profile === String(injected.profile)));
  // The dashboard is gone with the run: a click on a link (its chart is
  // fetched) says so on the page and is no page error; the tables stay.
  await page.click('#links tbody tr');
  await page.waitForFunction(() => !document.getElementById('connection').hidden, {timeout: 5000});
  assert.match(await page.$eval('#connection', (e) => e.textContent), /cannot reach the dashboard/);
  assert.equal(await page.$$eval('#vehicles tbody tr', (rows) => rows.length), 5);
  assert.deepEqual(pageErrors, [], 'errors on the page during the run and after it');
});

test('the report of the finished run renders the same charts offline', async () => {
  const report = platoon(['report', out, '--scenario', scenario]);
  const {code} = await report.exited;
  assert.equal(code, 0, report.output);
  const file = path.join(out, 'report.html');
  fs.copyFileSync(file, path.join(env.artifacts, 'report.html'));
  const offline = await browser.newPage();
  await offline.setViewport({width: 1400, height: 1000});
  const outside = [];
  await offline.setRequestInterception(true);
  offline.on('request', (req) => {
    if (req.url().startsWith('file:') || req.url().startsWith('data:')) return req.continue();
    outside.push(req.url());
    req.abort();
  });
  await offline.goto('file://' + file);
  await offline.waitForFunction(() => window.__report && window.__report.rendered, {timeout: 10000});
  assert.deepEqual(outside, [], 'the report asked for nothing outside its file');
  const charts = await offline.evaluate(() => ['e', 'v', 'a', 'u'].map((k) => {
    const c = window.Chart.getChart('chart-' + k);
    return {title: c.options.plugins.title.text, labels: c.data.datasets.map((d) => d.label),
            points: c.data.datasets.map((d) => d.data.length)};
  }));
  const live = await page.evaluate(() => ['e', 'v', 'a', 'u'].map((k) => {
    const c = window.Chart.getChart('chart-' + k);
    return {title: c.options.plugins.title.text, labels: c.data.datasets.map((d) => d.label)};
  }));
  assert.deepEqual(charts.map((c) => [c.title, c.labels]), live.map((c) => [c.title, c.labels]));
  // The whole run: 300 steps, every step charted (300 < 3000), spacing error
  // from step 0 for every follower.
  for (const c of charts) for (const n of c.points) assert.equal(n, 300);
  assert.equal(await offline.$$eval('#vehicles tbody tr', (r) => r.length), 5);
  assert.equal(await offline.$$eval('#links tbody tr', (r) => r.length), 6);
  const histogram = await offline.evaluate(() => window.Chart.getChart('histogram').data.datasets.length);
  assert.equal(histogram, 2, 'observed histogram and the stationary law');
  await screenshot(offline, 'report');
  await offline.close();
});

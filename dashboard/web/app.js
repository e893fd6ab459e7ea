// The live page: a snapshot, then the dashboard's frames over Server-Sent
// Events; the injection panel posts with the per-start token (from the URL's
// #token=..., kept in this tab's sessionStorage, never in a cookie).
(function () {
  'use strict';
  const V = window.PlatoonView;
  const $ = (id) => document.getElementById(id);
  const PAGE = 50;  // link rows per page
  const MAX_CHARTED = 12;  // followers per chart
  const MAX_POINTS = 200;  // points per series (60 s at 10 Hz is 600)

  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.get('token')) {
    sessionStorage.setItem('platoon-token', hash.get('token'));
    history.replaceState(null, '', location.pathname);
  }
  const token = sessionStorage.getItem('platoon-token') || '';

  // What tests and the benchmark read: frames seen, per-frame latency and
  // render times.
  const perf = window.__dash = {frames: 0, latency: [], renderMs: [], seq: 0, ready: false};

  let store = null, gap = null, stepS = 0.1, vehicles = 0, links = [], profiles = {};
  let charts = null, selected = null, page = 0, lastChartDraw = 0, events = new Map();
  let trailingDraw = null;

  function setStatus(st) {
    if (!st) return;
    const parts = [st.phase, 'step ' + (st.newest_step ?? '–')];
    if (st.tx !== undefined)
      parts.push('tx ' + st.tx, 'delivered ' + st.delivered, 'erased ' + st.erased,
                 'unmodeled ' + st.unmodeled, 'deadline misses ' + st.deadline_misses);
    if (st.missed_link_batches) parts.push('missed batches ' + st.missed_link_batches);
    $('run-status').textContent = parts.join(' · ');
    $('run-status').dataset.phase = st.phase;
  }

  function setStability(st) {
    if (!st) return;
    const v = V.verdictText(st);
    $('stability').className = 'badge ' + v.cls;
    $('stability-badge').textContent = v.badge;
    $('stability-text').textContent = v.text || st.note || '';
    $('stability').title = st.note || '';
    $('stability').dataset.state = st.state;
  }

  function addEvents(list) {
    for (const e of list || []) events.set(e.id, e);
    const ol = $('events');
    const items = [...events.values()].sort((a, b) => b.id - a.id).slice(0, 300);
    ol.replaceChildren(...items.map((e) => {
      const li = document.createElement('li');
      li.className = e.kind;
      li.dataset.kind = e.kind;
      li.textContent = 'step ' + e.step + ': ' + e.text;
      return li;
    }));
  }

  function renderLinks() {
    const rows = links.filter(V.linkFilter($('link-filter').value));
    const pages = Math.max(1, Math.ceil(rows.length / PAGE));
    page = Math.min(page, pages - 1);
    const tbody = $('links').tBodies[0];
    V.fillTable(tbody, rows.slice(page * PAGE, (page + 1) * PAGE), V.LINK_COLUMNS,
                ['sender', 'receiver', 'step']);
    for (const tr of tbody.rows)
      if (selected && +tr.dataset.sender === selected[0] && +tr.dataset.receiver === selected[1])
        tr.classList.add('selected');
    $('link-count').textContent = links.length + ' directed links' +
        (rows.length !== links.length ? ', ' + rows.length + ' shown' : '');
    const nav = $('link-pages');
    if (pages > 1) {
      nav.replaceChildren(...Array.from({length: pages}, (_, k) => {
        const b = document.createElement('button');
        b.textContent = String(k + 1);
        b.disabled = k === page;
        b.onclick = () => { page = k; renderLinks(); };
        return b;
      }));
    } else {
      nav.replaceChildren();
    }
    $('profiles-legend').replaceChildren(...Object.entries(profiles).map(([id, label]) => {
      const li = document.createElement('li');
      li.textContent = 'profile ' + id + ': ' + label;
      return li;
    }));
  }

  // Called from timers and clicks, nobody awaits it: a dashboard gone with
  // its run must not become an unhandled rejection. The chart keeps the
  // link's last history and the status line says why it stopped.
  async function showLink(sender, receiver) {
    selected = [sender, receiver];
    try {
      const res = await fetch('api/link?sender=' + sender + '&receiver=' + receiver);
      if (res.ok) charts.showLink(await res.json());
    } catch (e) {
      unreachable(e);
    }
  }

  function unreachable(e) {
    const line = $('connection');
    line.hidden = false;
    line.textContent = 'cannot reach the dashboard: ' + e;
  }

  function render(force) {
    const t0 = performance.now();
    V.fillTable($('vehicles').tBodies[0], V.vehicleRows(store, gap), V.VEHICLE_COLUMNS,
                ['vehicle', 'step']);
    V.drawRoad($('road'), store, gap);
    // Charts are the expensive part: at most twice a second, once a second
    // beyond 10 vehicles.
    const every = vehicles > 10 ? 1000 : 450;
    const due = force || t0 - lastChartDraw > every;
    // A skipped draw is made up for: the last frames of a run must show.
    clearTimeout(trailingDraw);
    if (!due) trailingDraw = setTimeout(() => render(true), every);
    if (due) {
      const followers = V.chartedFollowers(vehicles, MAX_CHARTED);
      charts.update(V.seriesOf(store, followers, gap, stepS, MAX_POINTS));
      $('charted').textContent = followers.length < vehicles - 1
          ? '(' + followers.length + ' of ' + (vehicles - 1) + ' followers: ' + followers.join(', ') + ')' : '';
      lastChartDraw = t0;
      if (selected) showLink(selected[0], selected[1]);
    }
    perf.renderMs.push(performance.now() - t0);
    if (perf.renderMs.length > 2000) perf.renderMs.shift();
  }

  function apply(frame, force) {
    if (frame.vehicles) vehicles = Math.max(vehicles, frame.vehicles);
    store.add(frame.states || []);
    if (frame.links) {
      links = V.linkRows(frame.links);
      profiles = frame.links.profiles || profiles;
      renderLinks();
      if (!selected && links.length) showLink(links[0].sender, links[0].receiver);
    }
    if (frame.status) setStatus(frame.status);
    if (frame.stability) setStability(frame.stability);
    if (frame.events) addEvents(frame.events);
    perf.seq = frame.seq;
    render(force);
    perf.frames++;
    if (frame.newest && frame.newest.step !== null)
      perf.latency.push([frame.newest.step, frame.newest.received_ms, Date.now()]);
    if (perf.latency.length > 20000) perf.latency.shift();
  }

  let source = null;
  async function connect() {
    if (source) source.close();
    const snap = await (await fetch('api/snapshot')).json();
    const sc = snap.scenario;
    if (sc) {
      gap = sc.desired_gap_m;
      stepS = sc.step_s;
      $('scenario-name').textContent = sc.name + ' · ' + sc.vehicles + ' vehicles · ' + sc.topology +
          ' · ' + sc.clock + ' · ' + sc.channel;
    } else {
      $('scenario-name').textContent = '(no scenario: spacing error and rho(S) need --scenario)';
    }
    store = new V.StateStore(600);
    events = new Map();
    vehicles = snap.vehicles;
    apply(snap, true);
    perf.ready = true;
    source = new EventSource('api/events?after=' + snap.seq);
    source.addEventListener('frame', (ev) => apply(JSON.parse(ev.data), false));
    source.addEventListener('resync', () => connect().catch(unreachable));
  }

  async function loadProfiles() {
    const res = await fetch('api/profiles');
    const list = res.ok ? await res.json() : [];
    const select = $('inject-profile');
    select.replaceChildren(...list.filter((p) => !p.error).map((p) => {
      const o = document.createElement('option');
      o.value = p.file;
      o.textContent = p.file + (p.name ? ' (' + p.name + ')' : '');
      return o;
    }));
    if (!list.length) select.replaceChildren(new Option('(no profiles folder)', ''));
  }

  function injectBody() {
    const scope = $('inject-scope').value;
    const target = {scope};
    if (scope === 'link' || scope === 'sender') target.sender = +$('inject-sender').value;
    if (scope === 'link' || scope === 'receiver') target.receiver = +$('inject-receiver').value;
    if (scope === 'distance') { target.min_m = +$('inject-min').value; target.max_m = +$('inject-max').value; }
    const source = document.querySelector('input[name=source]:checked').value;
    return source === 'profile' ? {profile: $('inject-profile').value, target}
                                : {channel: $('inject-channel').value, target};
  }

  async function inject(ev) {
    ev.preventDefault();
    const out = $('inject-result');
    out.className = 'result';
    out.textContent = 'sent, waiting for the emulator…';
    $('inject-send').disabled = true;
    try {
      const res = await fetch('api/inject', {
        method: 'POST',
        headers: {'Content-Type': 'application/json', 'X-Platoon-Token': token},
        body: JSON.stringify(injectBody()),
      });
      const body = await res.json();
      out.dataset.status = res.status;
      if (res.ok && body.accepted) {
        out.className = 'result accepted';
        out.textContent = 'accepted ' + body.command_id + ': profile ' + body.profile_id + ' from step ' +
            body.effective_step + ' on ' + body.links + ' link(s) (' + body.what + ')';
      } else if (res.ok) {
        out.className = 'result refused';
        out.textContent = 'rejected by the emulator: ' + body.reason;
      } else {
        out.className = 'result refused';
        out.textContent = 'refused (' + res.status + '): ' + body.error;
      }
      out.dataset.accepted = String(!!body.accepted);
    } catch (e) {
      out.className = 'result refused';
      out.textContent = 'failed: ' + e;
    } finally {
      $('inject-send').disabled = false;
    }
  }

  window.addEventListener('DOMContentLoaded', () => {
    charts = new V.ChartSet(window.Chart, $('charts'), $('histogram'));
    $('link-filter').addEventListener('input', () => { page = 0; renderLinks(); });
    $('links').tBodies[0].addEventListener('click', (ev) => {
      const tr = ev.target.closest('tr');
      if (tr) { showLink(+tr.dataset.sender, +tr.dataset.receiver); renderLinks(); }
    });
    $('inject-form').addEventListener('submit', inject);
    loadProfiles();
    connect().catch(unreachable);
  });
})();

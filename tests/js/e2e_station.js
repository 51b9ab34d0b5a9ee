#!/usr/bin/env node
// End to end: the web station in headless Chromium (Debian's, driven by playwright-core).
//   node e2e_station.js STATION_EXE WORLD OUT_DIR
// Starts a supervised exploration of WORLD with --web on a free port, opens the page with the
// operator token, sees the 3D stream and the grid (the grid's canvas in the map's shape, the view
// panned by a right-drag), approves the first ring, overrides one view by
// clicking and dragging on the grid, approves a door transition, stops, and then checks in the
// written session that the robot went where it was told. Writes OUT_DIR/page.png (a screenshot
// while a decision waits) and OUT_DIR/session. Then restarts the station on the same address
// (reviewing that session) and checks that the page reconnects by itself. Exits 0 when all holds,
// 1 with the reason if not.
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');

const [stationExe, world, outDir] = process.argv.slice(2);
if (!stationExe || !world || !outDir) {
  console.error('usage: e2e_station.js STATION_EXE WORLD OUT_DIR');
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const session = path.join(outDir, 'session');
const OVERRIDE = { x: 3.5, y: 1.2, yaw: 90 };

function fail(why) { throw new Error(why); }
let step = 'starting';
function stepTo(name) { step = name; console.log('step:', name); }
function check(ok, why) { if (!ok) fail(why); }

function startStation(args) {
  const child = spawn(stationExe, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let stdout = '';
  child.stderr.on('data', (d) => fs.appendFileSync(path.join(outDir, 'station.log'), d));
  const exited = new Promise((resolve) => child.on('exit', (code) => resolve(code)));
  const ready = new Promise((resolve, reject) => {
    child.stdout.on('data', (d) => {
      stdout += d;
      fs.appendFileSync(path.join(outDir, 'station.log'), d);
      const url = /web station: (\S+)/.exec(stdout), token = /^token: (\S+)$/m.exec(stdout);
      if (url && token) resolve({ url: url[1], token: token[1] });
    });
    exited.then((code) => reject(new Error('the station exited (' + code + ') before serving: ' + stdout)));
  });
  return { child, ready, exited };
}

// After an approval: until the approved decision is no longer the pending one. (The mission may
// execute it and propose the next before the page sees a state in between: waiting for a state
// without a decision missed that now and then.)
async function waitUntilDecided(page, approved, timeoutMs = 120000) {
  await page.waitForFunction((before) => {
    const key = (p) => JSON.stringify([p.kind, p.mode, p.goal, p.door]);
    return !state.pending || state.phase !== 'waiting' || key(state.pending) !== key(before);
  }, approved, { timeout: timeoutMs, polling: 100 });
}

async function waitForDecision(page, kind, timeoutMs = 120000) {
  await page.waitForFunction((k) => state && state.phase === 'waiting' && state.pending && (!k || state.pending.kind === k),
    kind, { timeout: timeoutMs, polling: 100 });
  return page.evaluate(() => state.pending);
}

async function main() {
  const station = startStation(['explore', '--world', world, '--start', '2,2,0', '--max-scans', '20',
    '--web', '127.0.0.1:0', '--exit-when-done', '--force', '--out', session]);
  const { url, token } = await station.ready;
  let review = null;
  console.log('station at', url);
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--no-first-run', '--disable-gpu'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1500, height: 1000 } });
    page.setDefaultTimeout(120000);
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('dialog', (d) => d.accept());
    stepTo('open the page');
    await page.goto(url + '#token=' + token);
    await page.waitForFunction(() => document.getElementById('connection').textContent === 'connected', null, { timeout: 120000 });
    await page.waitForFunction(() => state && state.operator === true, null, { timeout: 120000 });

    stepTo('approve the first ring');
    // The first ring: MakeFirstScan, then FastRoomScan's two more images.
    for (let k = 0; k < 2; ++k) {
      const p = await waitForDecision(page, 'view');
      check(['MakeFirstScan', 'FastRoomScan'].includes(p.mode), 'the ring comes first, not ' + p.mode);
      await page.click('#approve');
      await waitUntilDecided(page, p);
    }
    // Next the door (the ring saw all of room A; what lies behind the door is room B's), or a
    // view: the operator overrides it either way.
    await waitForDecision(page, null);
    stepTo('see the stream and the grid');
    // The stream shows the model; the grid has its picture and heat map.
    await page.waitForFunction(() => { const v = document.getElementById('view'); return v.complete && v.naturalWidth === 960; }, null, { timeout: 120000 });
    await page.waitForFunction(() => grid.image && grid.image.width > 10, null, { timeout: 120000 });
    // The grid's canvas takes the map's shape: the drawn map fills it, no empty band beside it.
    const fit = await page.evaluate(() => {
      const c = document.getElementById('grid');
      return { w: c.width, h: c.height, drawnW: grid.crop.w * grid.scale, drawnH: grid.crop.h * grid.scale };
    });
    check(Math.abs(fit.drawnW - fit.w) <= 2 && Math.abs(fit.drawnH - fit.h) <= 2,
          `the grid's map ${fit.drawnW.toFixed(0)} x ${fit.drawnH.toFixed(0)} px does not fill its canvas ${fit.w} x ${fit.h}`);
    // The 3D view pans with a right-drag (and orbits with a left one): the next frame asks for it.
    const view = await page.$eval('#view', (v) => { const r = v.getBoundingClientRect(); return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; });
    await page.mouse.move(view.x, view.y);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(view.x + 60, view.y + 20, { steps: 4 });
    await page.mouse.up({ button: 'right' });
    const panned = await page.evaluate(() => ({ panx: camera.panx, pany: camera.pany, yaw: camera.yaw }));
    check(panned.panx < -1 && panned.pany > 0.3 && panned.yaw === 0, 'a right-drag did not pan the view: ' + JSON.stringify(panned));
    await page.waitForFunction(() => { const v = document.getElementById('view'); return /panx=-1\.20/.test(v.src) && v.complete && v.naturalWidth === 960; },
                               null, { timeout: 120000 });
    console.log('the grid fills its canvas; the view panned to', JSON.stringify(panned));

    stepTo('override a view on the grid');
    // Override: press on the cell of the chosen view, drag towards +y (north, up on the grid).
    // First the grid picture of the current model: a newer one arriving between the press and
    // the release crops the canvas anew, and the press would land on another cell.
    await page.waitForFunction(() => state && grid.version === state.model_version, null, { timeout: 120000, polling: 100 });
    const at = await page.evaluate(({ x, y }) => {
      const [px, py] = toCanvas(x, y);
      const c = document.getElementById('grid'), r = c.getBoundingClientRect();
      return { x: r.left + px * r.width / c.width, y: r.top + py * r.height / c.height };
    }, OVERRIDE);
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    await page.mouse.move(at.x, at.y - 20, { steps: 4 });
    await page.mouse.move(at.x, at.y - 40, { steps: 4 });
    await page.mouse.up();
    await page.waitForFunction(() => /^override: /.test(document.getElementById('answer').textContent), null, { timeout: 120000 });
    console.log('override:', await page.textContent('#answer'));

    stepTo('approve views until a door is proposed, then the door');
    // Views until a door transition is proposed, then approve the door.
    let door = null;
    for (let k = 0; k < 25 && !door; ++k) {
      const p = await waitForDecision(page, null);
      if (p.kind === 'door') { door = p; break; }
      check(p.kind !== 'finish', 'the exploration finished without proposing the door');
      await page.click('#approve');
      await waitUntilDecided(page, p);
    }
    check(door, 'no door transition was proposed');
    await page.waitForSelector('#door-approve:not([disabled])');
    await page.waitForFunction(() => { const v = document.getElementById('view'); return v.naturalWidth === 960; });
    check(await page.evaluate(() => connections) === 1, 'the event stream reconnected while the station ran');
    await page.screenshot({ path: path.join(outDir, 'page.png') });
    await page.click('#door-approve');
    await page.waitForFunction(() => /^approved crossing door/.test(document.getElementById('answer').textContent), null, { timeout: 120000 });
    await waitForDecision(page, null);
    stepTo('stop');
    await page.click('#stop');
    await page.waitForFunction(() => /^stopping/.test(document.getElementById('answer').textContent), null, { timeout: 120000 });
    stepTo('the station writes the session and exits');
    const code = await station.exited;
    check(code === 1, 'a stopped exploration exits 1 (not finished), not ' + code);
    await page.waitForFunction(() => /^disconnected/.test(document.getElementById('connection').textContent), null, { timeout: 30000 });

    // A station restarted on the same address (here: reviewing the session just written): the
    // page reconnects by itself and shows it.
    stepTo('the page reconnects to a restarted station');
    review = startStation(['review', session, '--web', url.replace(/^http:\/\//, '').replace(/\/$/, '')]);
    await review.ready;
    await page.waitForFunction(() => document.getElementById('connection').textContent === 'connected' &&
      state && state.station === 'review', null, { timeout: 60000 });
    await page.waitForFunction(() => { const v = document.getElementById('view'); return v.complete && v.naturalWidth === 960; }, null, { timeout: 60000 });
    check(await page.evaluate(() => state.operator === false), 'the old token commands the new station');
    check(errors.length === 0, 'the page had errors: ' + errors.join('; '));
  } catch (e) {
    // What the page showed when it failed.
    const page = browser.contexts()[0] && browser.contexts()[0].pages()[0];
    if (page) {
      await page.screenshot({ path: path.join(outDir, 'failure.png') }).catch(() => {});
      const seen = await page.evaluate(() => ({
        connection: document.getElementById('connection').textContent, connections,
        phase: state && state.phase, station: state && state.station, answer: document.getElementById('answer').textContent,
        view: { src: document.getElementById('view').src, width: document.getElementById('view').naturalWidth },
      })).catch((err) => 'unreadable: ' + err.message);
      console.error('the page then:', JSON.stringify(seen));
    }
    throw e;
  } finally {
    await browser.close();
    if (review) review.child.kill('SIGTERM');
  }
  if (review) check(await review.exited === 0, 'the review did not end cleanly on SIGTERM');

  // The session log: the override and the door, and where the robot really went.
  const summary = JSON.parse(fs.readFileSync(path.join(session, 'summary.json')));
  const truth = JSON.parse(fs.readFileSync(path.join(session, 'truth.json'))).images;
  check(summary.end_reason === 'stopped by the operator', 'end reason: ' + summary.end_reason);
  const log = summary.log;
  const o = log.findIndex((e) => e.event === 'operator' && e.text.startsWith('override: the view at'));
  check(o >= 0, 'no override in the session log');
  const m = /\(([-\d.]+), ([-\d.]+), ([-\d.]+) deg\)/.exec(log[o].text);
  const asked = { x: +m[1], y: +m[2], yaw: +m[3] };
  check(Math.hypot(asked.x - OVERRIDE.x, asked.y - OVERRIDE.y) < 0.1 && Math.abs(asked.yaw - OVERRIDE.yaw) < 10,
    'the override asked for ' + JSON.stringify(asked) + ', not the clicked ' + JSON.stringify(OVERRIDE));
  const outcome = log.slice(o).find((e) => e.event === 'outcome');
  check(outcome && outcome.text.startsWith('done, 1 images'), 'the override was not carried out: ' + JSON.stringify(outcome));
  // The simulator's truth of the image taken there (truth.json is for evaluation tools like this).
  const taken = truth.find((t) => Math.hypot(t.x - asked.x, t.y - asked.y) < 0.15 &&
    Math.abs(((t.yaw_deg - asked.yaw + 540) % 360) - 180) < 5);
  check(taken, 'no image was taken within 0.15 m and 5 deg of ' + JSON.stringify(asked) + ': ' + JSON.stringify(truth));
  check(log.some((e) => e.event === 'operator' && e.text.startsWith('approved crossing door')), 'no door approval in the log');
  check(summary.doors.some((d) => d.used), 'no door is marked used');
  // No image after the crossing (stopped at the next ring): its estimated pose says where it is.
  check(summary.final_pose.x > 5.1, 'the robot is not in the second room: ' + JSON.stringify(summary.final_pose));
  check(summary.refused_motions === 0, summary.refused_motions + ' refused motions');
  console.log('ok: override to', asked, 'taken at', taken, '; door crossed; session', session);
}

main().then(() => process.exit(0), (e) => { console.error('FAILED at "' + step + '":', e.message); process.exit(1); });

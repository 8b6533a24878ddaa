// The operator station in a real headless Chromium (Debian's chromium, driven by
// playwright-core): a whole mission runs through `saviour launch` (test room, two exploring
// robots with routing, SLAM, victim detection and navigation, the station on its own domain fed
// over the emulated radio), and the test checks, as an operator would see it:
//   1. the page loads from the running mission and shows both robots and a merged map;
//   2. the robots move on the map (their positions change), and the radio links show;
//   3. a goal set by clicking on the canvas makes that robot drive toward it (its distance to
//      the goal shrinks, by the page's own state);
//   4. a victim photo opens from the gallery. If the detector has not reported a victim by
//      then, one VictimReport with a JPEG (tests/data/station/victim.jpg, a simulator camera
//      view of the test room's victim) is published on robot1's domain with `saviour topic pub`
//      and the test says so;
//   5. keyboard teleop switches robot2 to teleop, and it stands still once the key is released;
//   6. map.png and map.svg export the merged map; the page's frame time is printed (FRAME_TIME).
// Screenshots go to ARTIFACT_DIR. Generous timeouts: the machine is loaded.
//
//   node station_browser_test.mjs BIN_DIR SOURCE_DIR ARTIFACT_DIR [--robots N --launch FILE
//        --seconds S --port P --domain-base D]   (the last form measures only)
import {chromium} from 'playwright-core';
import {spawn, execFileSync} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const [binDir, sourceDir, artifactDir, ...rest] = process.argv.slice(2);
const option = (name, fallback) => {
  const i = rest.indexOf(name);
  return i >= 0 ? rest[i + 1] : fallback;
};
const measureOnly = rest.includes('--robots');
const robotsWanted = Number(option('--robots', '2'));
const port = Number(option('--port', '18085'));
const domainBase = Number(option('--domain-base', '93'));
const seconds = Number(option('--seconds', '60'));
const launchFile = option('--launch', path.join(sourceDir, 'tests/station/station_mission.yaml'));
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

fs.mkdirSync(artifactDir, {recursive: true});
const runDir = path.join(artifactDir, 'run');
fs.rmSync(runDir, {recursive: true, force: true});
const photosDir = path.join(artifactDir, 'photos');
fs.rmSync(photosDir, {recursive: true, force: true});

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const log = (...a) => console.log('[station test]', ...a);
let launch = null;
let browser = null;
let failed = false;
const pids = {};  // component -> pid, from the launcher's output

// CPU seconds (user + system) of a process so far, from /proc.
function cpuSeconds(pid) {
  try {
    const f = fs.readFileSync(`/proc/${pid}/stat`, "utf8");
    const fields = f.slice(f.lastIndexOf(")") + 2).split(" ");
    return (Number(fields[11]) + Number(fields[12])) / 100;  // utime, stime in clock ticks
  } catch (e) {
    return NaN;
  }
}

function fail(message) {
  failed = true;
  throw new Error(message);
}

async function waitFor(what, fn, timeoutMs, intervalMs = 500) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    last = await fn();
    if (last) return last;
    if (launch && launch.exitCode !== null) fail(`mission ended (code ${launch.exitCode}) while waiting for ${what}`);
    await sleep(intervalMs);
  }
  fail(`timed out after ${timeoutMs / 1000} s waiting for ${what}`);
}

async function stopMission() {
  if (!launch || launch.exitCode !== null) return;
  launch.kill('SIGINT');
  for (let i = 0; i < 60 && launch.exitCode === null; ++i) await sleep(500);
  if (launch.exitCode === null) launch.kill('SIGKILL');
}

async function main() {
  const args = [path.join(binDir, 'saviour'), 'launch', launchFile, `domain_base:=${domainBase}`,
    `http_port:=${port}`, `photos_dir:=${photosDir}`, '--run-dir', runDir];
  if (measureOnly) {
    const ids = Array.from({length: robotsWanted}, (_, i) => `robot${i + 1}`);
    args.push(`robots:=${robotsWanted}`, `robot_list:=${ids.join(",")}`,
      `direct:=${ids.map((id, i) => `${id}=${domainBase + i + 1}`).join(",")}`);
  }
  log('starting', args.slice(1).join(' '));
  launch = spawn(args[0], args.slice(1), {stdio: ['ignore', 'pipe', 'pipe']});
  const output = fs.createWriteStream(path.join(artifactDir, 'launch.out'));
  launch.stdout.pipe(output);
  launch.stdout.on("data", (chunk) => {
    for (const m of String(chunk).matchAll(/started (\S+) \(pid (\d+)\)/g)) pids[m[1]] = Number(m[2]);
  });
  launch.stderr.pipe(output);

  const url = `http://127.0.0.1:${port}/`;
  await waitFor('the station web server', async () => {
    try { return (await fetch(url + 'state.json')).ok; } catch (e) { return false; }
  }, 120000, 1000);
  log('station answers at', url);

  browser = await chromium.launch({executablePath: chromiumPath, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage']});
  const page = await browser.newPage({viewport: {width: 1400, height: 850}});
  page.on('pageerror', (e) => { log('PAGE ERROR', e.message); failed = true; });
  await page.goto(url);
  await page.waitForSelector('canvas#map');

  // 1. Robots and the map appear.
  const state = () => page.evaluate(() => {
    const S = window.station;
    const robots = {};
    for (const [id, r] of Object.entries(S.robots)) robots[id] = {x: r.x, y: r.y, mode: r.mode};
    return {updates: S.updates, robots, order: S.order, segments: S.segments.length,
      victims: Object.values(S.victims).map((v) => ({id: v.id, photos: v.photos.length})),
      replies: S.replies.slice(-5)};
  });
  const first = await waitFor('every robot on the page with a pose and a merged map', async () => {
    const s = await state();
    const placed = s.order.filter((id) => s.robots[id] && s.robots[id].x !== undefined);
    return placed.length === robotsWanted && s.segments > 0 ? s : null;
  }, 180000);
  log('page shows', first.order.join(', '), 'and', first.segments, 'merged segments');

  await page.screenshot({path: path.join(artifactDir, '1_loaded.png')});

  if (measureOnly) {
    const before = Object.fromEntries(Object.entries(pids).map(([n, pid]) => [n, cpuSeconds(pid)]));
    const clock0 = await page.evaluate(() => document.getElementById("clock").textContent);
    const t0 = Date.now();
    const frames0 = await page.evaluate(() => window.station.frames.length);
    await page.evaluate(() => { window.station.frames.length = 0; });
    await sleep(seconds * 1000);
    const wall = (Date.now() - t0) / 1000;
    const cpu = {};
    for (const [n, pid] of Object.entries(pids)) cpu[n] = +(100 * (cpuSeconds(pid) - before[n]) / wall).toFixed(1);
    const clock1 = await page.evaluate(() => document.getElementById("clock").textContent);
    console.log("CPU_PERCENT " + JSON.stringify({robots: robotsWanted, wall_s: +wall.toFixed(1), mission_clock: [clock0, clock1], frames_before: frames0, cpu}));
    await report(page);
    await page.screenshot({path: path.join(artifactDir, 'measure.png')});
    return;
  }

  // 2. They move.
  const moved = await waitFor('a robot to move more than 0.5 m on the map', async () => {
    const s = await state();
    for (const id of s.order) {
      const a = first.robots[id], b = s.robots[id];
      const d = Math.hypot(b.x - a.x, b.y - a.y);
      if (d > 0.5) return {id, d};
    }
    return null;
  }, 120000);
  log(`${moved.id} moved ${moved.d.toFixed(2)} m on the map`);
  await page.screenshot({path: path.join(artifactDir, '2_moving.png')});
  // The radio links (routing's link reports, on the station domain).
  const links = await waitFor('radio links in the network view', () => page.evaluate(() =>
    window.station.network.links.length > 0 ? window.station.network.links : null), 60000);
  log('network view:', links.map((l) => `${l.from}->${l.to} ${l.signal_dbm} dBm`).join(', '));

  // 3. A goal by clicking on the canvas.
  await page.click('#robot-robot1 .name');
  await page.check('input[name=tool][value=goal]');
  let s = await state();
  const r1 = s.robots.robot1, r2 = s.robots.robot2;
  const candidates = [[4.6, 6.6], [1.3, 1.3], [4.8, 2.8], [1.2, 6.8], [3.0, 5.0]];
  // The nearest candidate at least 2.5 m away (far enough to see it drive, near enough that the
  // potential field does not have to find its way around the room's box), else the farthest.
  // Not near robot2: the teammate's repulsion would hold robot1 off a goal next to it (a CI
  // run on a loaded machine timed out so, with robot2 0.9 m from the goal).
  const away = (g) => Math.hypot(g[0] - r1.x, g[1] - r1.y);
  const free = candidates.filter(([x, y]) => Math.hypot(x - r2.x, y - r2.y) > 2.0);
  const far = free.filter((g) => away(g) >= 2.5).sort((a, b) => away(a) - away(b));
  const goal = far.length > 0 ? far[0] : free.sort((a, b) => away(b) - away(a))[0];
  const start = Math.hypot(goal[0] - r1.x, goal[1] - r1.y);
  // Hold the view still (as an operator does by zooming) so the map cannot refit between
  // computing the click position and clicking.
  const [px, py] = await page.evaluate(([x, y]) => {
    window.stationView.view.auto = false;
    return window.stationView.toScreen(x, y);
  }, goal);
  await page.click('canvas#map', {position: {x: px, y: py}});
  log(`clicked goal (${goal}) for robot1 at (${r1.x.toFixed(2)}, ${r1.y.toFixed(2)}): ${start.toFixed(2)} m away`);
  const reply = await waitFor('the station to accept the goal', async () => {
    const t = await state();
    return t.replies.find((r) => r.ok !== undefined);
  }, 20000);
  if (!reply.ok) fail('goal refused: ' + reply.error);
  let best = start;
  await waitFor('robot1 to close half the distance to its goal (or within 0.8 m)', async () => {
    const t = await state();
    const d = Math.hypot(goal[0] - t.robots.robot1.x, goal[1] - t.robots.robot1.y);
    best = Math.min(best, d);
    return d < Math.max(0.8, start / 2) ? d : null;
  }, 240000);  // the field may need a repeller or two to leave a corner
  log(`robot1 drove toward the goal: ${start.toFixed(2)} m -> ${best.toFixed(2)} m (mode ${(await state()).robots.robot1.mode})`);
  await page.screenshot({path: path.join(artifactDir, '3_goal.png')});

  // 4. A victim photo opens.
  s = await state();
  if (!s.victims.some((v) => v.photos > 0)) {
    log('no victim with a photo reported by the detector yet: publishing one VictimReport with a JPEG fixture');
    publishVictim();
  } else {
    log('victim reported by the detector:', JSON.stringify(s.victims));
  }
  await waitFor('a victim with a photo in the gallery', async () => {
    return (await state()).victims.some((v) => v.photos > 0);
  }, 60000);
  await page.click('#victims img.thumb');
  await page.waitForSelector('#photo-viewer:not([hidden])', {timeout: 10000});
  await waitFor('the photo to load', () => page.evaluate(() => {
    const img = document.getElementById('photo-large');
    return img.complete && img.naturalWidth > 0;
  }), 10000);
  log('victim photo opened:', await page.evaluate(() => document.getElementById('photo-caption').textContent));
  await page.screenshot({path: path.join(artifactDir, '4_victim_photo.png')});
  await page.click('#photo-viewer');
  await page.screenshot({path: path.join(artifactDir, '5_station.png')});

  // 5. Keyboard teleop, and the dead-man: robot2 switches to teleop while the key is held and
  // stands still once it is released.
  await page.click('#robot-robot2 .name');
  await page.focus('canvas#map');
  const beforeTeleop = (await state()).robots.robot2;
  await page.keyboard.down('ArrowUp');
  await waitFor('robot2 to report mode teleop', async () => (await state()).robots.robot2.mode === 'teleop', 30000);
  await sleep(1500);
  const held = (await state()).robots.robot2;
  await page.keyboard.up('ArrowUp');
  await sleep(1500);
  const released = (await state()).robots.robot2;
  await sleep(2000);
  const later = (await state()).robots.robot2;
  const drift = Math.hypot(later.x - released.x, later.y - released.y);
  log(`teleop: robot2 moved ${Math.hypot(held.x - beforeTeleop.x, held.y - beforeTeleop.y).toFixed(2)} m while the key was held, ` +
    `${drift.toFixed(3)} m in the 2 s after the release`);
  if (drift > 0.15) fail(`robot2 kept moving after the teleop key was released (${drift.toFixed(2)} m)`);
  // 6. The exports: an occupancy PNG and an SVG of the merged map, kept as artifacts.
  const png = Buffer.from(await (await fetch(url + 'map.png')).arrayBuffer());
  if (png.length < 100 || png.readUInt32BE(0) !== 0x89504e47) fail('map.png is not a PNG');
  const svg = await (await fetch(url + 'map.svg')).text();
  if (!svg.includes('<svg') || !svg.includes('<line')) fail('map.svg has no lines');
  fs.writeFileSync(path.join(artifactDir, 'map.png'), png);
  fs.writeFileSync(path.join(artifactDir, 'map.svg'), svg);
  log(`exports: map.png ${png.length} bytes, map.svg ${svg.length} bytes`);
  await report(page);
}

function publishVictim() {
  const jpeg = fs.readFileSync(path.join(sourceDir, 'tests/data/station/victim.jpg'));
  const yaml = `{victim_id: fixture/1, robot_id: robot1, header: {frame_id: map}, position: {x: 8.5, y: 5.0}, ` +
    `confidence: 0.9, evidence: 1, detector: "test fixture", snapshot: {format: jpeg, data: [${[...jpeg].join(',')}]}}`;
  execFileSync(path.join(binDir, 'saviour'), ['topic', 'pub', '/robot1/victims', 'saviour_msgs/msg/VictimReport',
    yaml, '--domain', String(domainBase + 1), '--qos', 'events', '--count', '3', '--rate', '1',
    '--wait-matched', '1'],
  {stdio: 'inherit', timeout: 60000});
}

async function report(page) {
  const frames = await page.evaluate(() => window.station.frames.slice());
  frames.sort((a, b) => a - b);
  const q = (p) => frames[Math.min(frames.length - 1, Math.floor(p * frames.length))];
  const mean = frames.reduce((a, b) => a + b, 0) / Math.max(1, frames.length);
  const updates = await page.evaluate(() => window.station.updates);
  console.log('FRAME_TIME ' + JSON.stringify({robots: robotsWanted, frames: frames.length, updates,
    mean_ms: +mean.toFixed(2), p50_ms: +q(0.5).toFixed(2), p95_ms: +q(0.95).toFixed(2),
    max_ms: +frames[frames.length - 1].toFixed(2)}));
}

try {
  await main();
} catch (e) {
  failed = true;
  console.error('[station test] FAILED:', e.message);
} finally {
  if (browser) await browser.close().catch(() => {});
  await stopMission();
  log('mission stopped; logs in', runDir);
}
if (failed) process.exit(1);
log('PASSED');

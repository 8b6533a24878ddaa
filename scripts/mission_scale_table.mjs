// The mission scale benchmark's table and plots (scripts/bench_mission_scale): reads every
// OUT_DIR/robotsN run folder (sim.log, components.json, report/report.json) and prints a
// Markdown table; writes OUT_DIR/scale_cpu.svg, scale_work.svg and scale_rtf.svg.
//   node scripts/mission_scale_table.mjs OUT_DIR
import fs from 'node:fs';
import path from 'node:path';

const out = process.argv[2];
if (!out) {
  console.error('usage: node scripts/mission_scale_table.mjs OUT_DIR');
  process.exit(2);
}
const readJson = (file) => JSON.parse(fs.readFileSync(file, 'utf8'));
const robotComponents = ['slam', 'victims', 'navigation', 'routing'];

const rows = [];
for (const name of fs.readdirSync(out)) {
  const match = /^robots(\d+)$/.exec(name);
  const dir = path.join(out, name);
  if (!match || !fs.existsSync(path.join(dir, 'report', 'report.json'))) continue;
  const robots = Number(match[1]);
  const report = readJson(path.join(dir, 'report', 'report.json'));
  const components = readJson(path.join(dir, 'components.json')).components;
  const sim = /simulated ([\d.]+) s in ([\d.]+) s wall time/.exec(
      fs.readFileSync(path.join(dir, 'sim.log'), 'utf8'));
  const simSeconds = sim ? Number(sim[1]) : report.duration_s;
  const wallSeconds = sim ? Number(sim[2]) : NaN;
  // CPU per component as a percentage of one core over the simulated run.
  const cpu = (c) => 100 * c.cpu_s / wallSeconds;
  const perRobot = {};
  for (const kind of robotComponents) {
    const of = components.filter((c) => c.name.endsWith('/' + kind));
    perRobot[kind] = {
      cpu: of.reduce((sum, c) => sum + cpu(c), 0) / Math.max(1, of.length),
      memory: of.reduce((sum, c) => sum + c.peak_rss_mb, 0) / Math.max(1, of.length),
    };
  }
  const single = (n) => components.find((c) => c.name === n) || {cpu_s: 0, peak_rss_mb: 0};
  const airBytes = report.radio.nodes.filter((n) => n.id !== 'station')
      .reduce((sum, n) => sum + n.data_bytes_sent + n.control_bytes_sent, 0);
  const minutes = report.duration_s / 60;
  rows.push({
    robots,
    rtf: simSeconds / wallSeconds,
    perRobot,
    robotCpu: robotComponents.reduce((sum, k) => sum + perRobot[k].cpu, 0),
    robotMemory: robotComponents.reduce((sum, k) => sum + perRobot[k].memory, 0),
    sim: cpu(single('sim')),
    station: cpu(single('station')) + cpu(single('station_routing')),
    recorder: cpu(single('recorder')),
    airKBps: airBytes / robots / 1000 / report.duration_s,
    victimsPerMinute: report.victims.found / minutes,
    exploredPerMinute: report.explored.explored_m2 / minutes,
    ate: report.robots.reduce((sum, r) => sum + r.ate_rmse_m, 0) / report.robots.length,
    found: report.victims.found,
    falsePositives: report.victims.false_positives,
  });
}
rows.sort((a, b) => a.robots - b.robots);
if (rows.length === 0) {
  console.error(`no robotsN/report/report.json under ${out}`);
  process.exit(1);
}

const f = (x, d = 1) => Number.isFinite(x) ? x.toFixed(d) : '-';
console.log('| robots | real-time factor | CPU per robot (% of a core): slam / victims / navigation / routing = total | memory per robot (MB) | simulator CPU % | station + its routing CPU % | recorder CPU % | air traffic per robot (kB/s) | victims found per sim minute (false) | explored m² per sim minute | mean SLAM ATE (m) |');
console.log('|---|---|---|---|---|---|---|---|---|---|---|');
for (const r of rows) {
  const p = r.perRobot;
  console.log(`| ${r.robots} | ${f(r.rtf, 2)} | ${f(p.slam.cpu)} / ${f(p.victims.cpu)} / ${f(p.navigation.cpu)} / ${f(p.routing.cpu)} = ${f(r.robotCpu)} | ${f(r.robotMemory, 0)} | ${f(r.sim)} | ${f(r.station)} | ${f(r.recorder)} | ${f(r.airKBps, 2)} | ${f(r.victimsPerMinute, 2)} (${r.falsePositives}) | ${f(r.exploredPerMinute, 0)} | ${f(r.ate, 2)} |`);
}

// Line plots over the robot counts.
function plot(file, title, yLabel, series) {
  const width = 560, height = 320, left = 56, right = 150, top = 34, bottom = 44;
  const w = width - left - right, h = height - top - bottom;
  const xs = rows.map((r) => r.robots);
  // Four gridlines at a round step (1, 2, 2.5 or 5 times a power of ten).
  const top_value = Math.max(1e-9, ...series.flatMap((s) => rows.map(s.value)));
  const magnitude = 10 ** Math.floor(Math.log10(top_value / 4));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * magnitude).find((m) => 4 * m >= top_value);
  const yMax = 4 * step;
  const X = (robots) => left + w * (xs.length > 1 ? xs.indexOf(robots) / (xs.length - 1) : 0.5);
  const Y = (v) => top + h * (1 - v / yMax);
  const colours = ['#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#d62728', '#17becf'];
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" font-family="sans-serif" font-size="11">\n<rect width="100%" height="100%" fill="white"/>\n<text x="${left}" y="20" font-size="14">${title}</text>\n`;
  for (let i = 0; i <= 4; ++i) {
    const v = yMax * i / 4;
    svg += `<line x1="${left}" y1="${Y(v)}" x2="${left + w}" y2="${Y(v)}" stroke="#ddd"/><text x="${left - 6}" y="${Y(v) + 4}" text-anchor="end">${+v.toPrecision(3)}</text>\n`;
  }
  for (const robots of xs) {
    svg += `<text x="${X(robots)}" y="${top + h + 16}" text-anchor="middle">${robots}</text>\n`;
  }
  svg += `<text x="${left + w / 2}" y="${height - 8}" text-anchor="middle">robots</text>\n`;
  svg += `<text x="14" y="${top + h / 2}" transform="rotate(-90 14 ${top + h / 2})" text-anchor="middle">${yLabel}</text>\n`;
  series.forEach((s, i) => {
    const points = rows.map((r) => `${X(r.robots)},${Y(s.value(r))}`).join(' ');
    svg += `<polyline fill="none" stroke="${colours[i]}" stroke-width="2" points="${points}"/>\n`;
    svg += `<text x="${left + w + 10}" y="${top + 14 * i + 10}" fill="${colours[i]}">${s.name}</text>\n`;
  });
  fs.writeFileSync(path.join(out, file), svg + '</svg>\n');
}
plot('scale_cpu.svg', 'CPU per robot and per shared component', '% of one core', [
  ...robotComponents.map((k) => ({name: `robot's ${k}`, value: (r) => r.perRobot[k].cpu})),
  {name: 'simulator', value: (r) => r.sim},
  {name: 'recorder', value: (r) => r.recorder},
]);
plot('scale_work.svg', 'Work per simulated minute', 'per simulated minute', [
  {name: 'explored m²', value: (r) => r.exploredPerMinute},
  {name: 'victims found x 100', value: (r) => 100 * r.victimsPerMinute},
]);
plot('scale_rtf.svg', 'Real-time factor achieved (target 1)', 'simulated s / wall s', [
  {name: 'real-time factor', value: (r) => r.rtf},
]);
console.log(`\nplots: ${['scale_cpu.svg', 'scale_work.svg', 'scale_rtf.svg'].map((f) => path.join(out, f)).join(', ')}`);

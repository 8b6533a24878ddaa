// Turns dds_benchmark's JSON (--benchmark_format=json with repetitions) into the Markdown
// tables of docs/PERFORMANCE.md: medians over repetitions, each variant next to plain Fast DDS.
//
//   node components/dds/bench/bench_table.mjs bench.json
import { readFileSync } from "node:fs";

// Google Benchmark writes NaN (e.g. the cv of a counter that is always 0), which JSON lacks.
const text = readFileSync(process.argv[2], "utf8").replace(/: (-?)(nan|NaN)\b/g, ": null");
const { benchmarks, context } = JSON.parse(text);
const medians = benchmarks.filter((b) => b.aggregate_name === "median");
const rows = {};  // rows[kind][case][variant] = counters
for (const b of medians) {
  const [kind, c, variant] = b.run_name.split("/");
  ((rows[kind] ??= {})[c] ??= {})[variant] = b;
}
const f = (x, d = 1) => (x === undefined ? "—" : x.toFixed(d));
console.log(`Machine: ${context.num_cpus} CPUs at ${context.mhz_per_cpu} MHz, ${context.date}.\n`);
console.log("One-way latency (round trip / 2), µs, median of the repetitions' p50 and p99:\n");
console.log("| message | variant | p50 | p99 | p50 vs plain |");
console.log("|---|---|---|---|---|");
for (const [c, variants] of Object.entries(rows.Latency ?? {})) {
  const base = variants.plain?.p50_us;
  for (const [v, b] of Object.entries(variants)) {
    const ratio = base ? `${((b.p50_us / base - 1) * 100).toFixed(0)} %` : "—";
    console.log(`| ${c} (${b.bytes} B) | ${v} | ${f(b.p50_us)} | ${f(b.p99_us)} | ${v === "plain" ? "" : ratio} |`);
  }
}
console.log("\nThroughput, reliable keep-all bursts, median of the repetitions:\n");
console.log("| message | variant | msgs/s | MB/s | lost | vs plain |");
console.log("|---|---|---|---|---|---|");
for (const [c, variants] of Object.entries(rows.Throughput ?? {})) {
  const base = variants.plain?.msgs_per_s;
  for (const [v, b] of Object.entries(variants)) {
    const ratio = base ? `${((b.msgs_per_s / base - 1) * 100).toFixed(0)} %` : "—";
    console.log(`| ${c} | ${v} | ${f(b.msgs_per_s, 0)} | ${f(b.MB_per_s, 1)} | ${b.lost} | ${v === "plain" ? "" : ratio} |`);
  }
}

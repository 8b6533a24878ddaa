// Independent check of Saviour's wire format: every ROS 2 standard type that Saviour
// publishes is captured off the wire (`saviour topic echo --raw`, a separate process) and
// decoded with Foxglove's ROS 2 CDR reader using the official ROS 2 Humble definitions from
// @foxglove/rosmsg-msgs-common — code that shares nothing with ours. Decoded fields must equal
// what wire_fixture sent.
//
//   node check_ros2_wire.mjs BIN_DIR TEST_BIN_DIR DOMAIN
import { spawn, spawnSync } from "node:child_process";
import { createInterface } from "node:readline";
import { ros2humble } from "@foxglove/rosmsg-msgs-common";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const [binDir, testBinDir, domain] = process.argv.slice(2);
if (!domain) {
  console.error("usage: node check_ros2_wire.mjs BIN_DIR TEST_BIN_DIR DOMAIN");
  process.exit(2);
}

const fixture = spawn(`${testBinDir}/wire_fixture`, ["--domain", domain], {
  stdio: ["ignore", "pipe", "inherit"],
});
const killFixture = () => fixture.kill("SIGTERM");
process.on("exit", killFixture);
setTimeout(() => {
  console.error("timeout: the check took more than 120 s");
  process.exit(1);
}, 120000).unref();

const manifest = [];
await new Promise((resolve, reject) => {
  const lines = createInterface({ input: fixture.stdout });
  lines.on("line", (line) => {
    if (line === "ready") resolve();
    else manifest.push(JSON.parse(line));
  });
  fixture.on("exit", (code) => reject(new Error(`wire_fixture exited with ${code}`)));
});

// Float32 fields lose precision; compare what the wire can carry.
function equal(decoded, expected, path, errors) {
  if (typeof decoded === "bigint") decoded = Number(decoded);
  if (ArrayBuffer.isView(decoded)) decoded = Array.from(decoded);
  // Foxglove represents builtin time and duration as {sec, nsec}; ROS 2 names it nanosec.
  if (decoded !== null && typeof decoded === "object" && "sec" in decoded && "nsec" in decoded &&
      !Array.isArray(decoded)) {
    decoded = { sec: decoded.sec, nanosec: decoded.nsec };
  }
  if (Array.isArray(expected)) {
    if (!Array.isArray(decoded) || decoded.length !== expected.length) {
      errors.push(`${path}: expected ${expected.length} elements, got ${JSON.stringify(decoded)}`);
      return;
    }
    expected.forEach((e, i) => equal(decoded[i], e, `${path}[${i}]`, errors));
  } else if (expected !== null && typeof expected === "object") {
    for (const key of Object.keys(expected)) {
      if (decoded === null || typeof decoded !== "object" || !(key in decoded)) {
        errors.push(`${path}.${key}: missing in the decoded message`);
        continue;
      }
      equal(decoded[key], expected[key], `${path}.${key}`, errors);
    }
    for (const key of Object.keys(decoded)) {
      if (!(key in expected)) errors.push(`${path}.${key}: decoded but never sent`);
    }
  } else if (typeof expected === "number") {
    const ok = decoded === expected || Math.fround(decoded) === Math.fround(expected);
    if (!ok) errors.push(`${path}: expected ${expected}, got ${decoded}`);
  } else if (decoded !== expected) {
    errors.push(`${path}: expected ${JSON.stringify(expected)}, got ${JSON.stringify(decoded)}`);
  }
}

let failures = 0;
let checked = 0;
for (const { type, topic, expected } of manifest) {
  const rosName = type.replace("/msg/", "/");
  const root = ros2humble[rosName];
  if (type.startsWith("saviour_msgs/")) continue;  // not ROS 2 standard types
  if (!root) {
    console.error(`FAIL ${type}: no ROS 2 Humble definition named ${rosName}`);
    failures++;
    continue;
  }
  const echo = spawnSync(`${binDir}/saviour`,
    ["topic", "echo", topic, "--raw", "--count", "1", "--timeout", "20", "--domain", domain],
    { encoding: "utf8" });
  if (echo.status !== 0) {
    console.error(`FAIL ${type}: saviour topic echo --raw exited ${echo.status}: ${echo.stderr}`);
    failures++;
    continue;
  }
  const bytes = Buffer.from(echo.stdout.trim().split("\n")[0], "hex");
  const definitions = [root, ...Object.values(ros2humble).filter((d) => d !== root)];
  let decoded;
  try {
    decoded = new MessageReader(definitions).readMessage(bytes);
  } catch (e) {
    console.error(`FAIL ${type}: Foxglove's reader rejected ${bytes.length} bytes: ${e.message}`);
    failures++;
    continue;
  }
  const errors = [];
  equal(decoded, expected, type, errors);
  if (errors.length > 0) {
    console.error(`FAIL ${type}:\n  ${errors.slice(0, 10).join("\n  ")}`);
    failures++;
  } else {
    console.log(`ok   ${type} (${bytes.length} bytes)`);
  }
  checked++;
}
console.log(`${checked} standard types checked, ${failures} failed`);
killFixture();
process.exit(failures === 0 && checked >= 20 ? 0 : 1);

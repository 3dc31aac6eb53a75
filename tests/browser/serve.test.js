// `tampc serve` in a real browser (headless chromium through puppeteer-core) and over HTTP.
//
//   node tests/browser/serve.test.js --tampc build/src/cli/tampc [--screenshot FILE]
//
// Run from the repository root. It makes a root folder with the kitchen example, a large
// generated world (whose plan times out) and a symbolic link that leads out of the root, starts
// the server on a free port, and checks what docs/viewer.md promises: the page plans the worked
// example (verdict and step count in the viewer frame, against the CLI's own plan), paths outside
// the root are refused (`..`, absolute, a symbolic link out), an oversized body is refused, a plan
// that times out is answered and the server stays up, 20 concurrent plan requests are all
// answered correctly, a malformed request is a 4xx, and SIGTERM stops the server.
"use strict";
const { spawn, spawnSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const puppeteer = require("puppeteer-core");

const argv = process.argv.slice(2);
const option = (name) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : undefined; };
const tampc = path.resolve(option("--tampc") || "build/src/cli/tampc");
const screenshot = option("--screenshot");
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";

let failures = 0;
function check(ok, what) {
  console.log((ok ? "ok   " : "FAIL ") + what);
  if (!ok) failures++;
}

function makeRoot() {
  const root = fs.mkdtempSync(path.join(os.tmpdir(), "tampc-serve-"));
  for (const f of ["outlines/pack_process_store.tp", "examples/kitchen/kitchen.tp", "examples/kitchen/tidy.tp"]) {
    fs.mkdirSync(path.join(root, path.dirname(f)), { recursive: true });
    fs.copyFileSync(f, path.join(root, f));
  }
  const big = spawnSync("python3", ["bench/generate_world.py", "--objects", "1000", "-o", path.join(root, "big.tp")]);
  if (big.status !== 0) throw new Error("cannot generate the large world: " + big.stderr);
  fs.symlinkSync("/etc/passwd", path.join(root, "escape.tp"));
  return root;
}

function startServer(root) {
  return new Promise((resolve, reject) => {
    const child = spawn(tampc, ["serve", "--port", "0", "--root", root, "--timeout", "1"], { stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    child.stdout.on("data", (d) => {
      out += d;
      const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(out);
      if (m) resolve({ child, port: Number(m[1]), output: () => out });
    });
    child.on("exit", (code) => reject(new Error("the server exited with " + code + ": " + out)));
  });
}

async function main() {
  const root = makeRoot();
  const server = await startServer(root);
  const base = `http://127.0.0.1:${server.port}`;
  const post = (p, body, raw) => fetch(base + p, { method: "POST", headers: { "Content-Type": "application/json" },
                                                   body: raw === undefined ? JSON.stringify(body) : raw });
  const kitchen = { outline: "outlines/pack_process_store.tp", domain: "examples/kitchen/kitchen.tp",
                    scene: "examples/kitchen/tidy.tp", binds: ["machine=dishwasher"], max_length: 100 };
  const cli = JSON.parse(spawnSync(tampc, ["outlines/pack_process_store.tp", "--domain", "examples/kitchen/kitchen.tp",
      "--scene", "examples/kitchen/tidy.tp", "--bind", "machine=dishwasher", "--max-length", "100", "--emit", "json"],
      { encoding: "utf-8" }).stdout);
  const browser = await puppeteer.launch({ executablePath: chromium, headless: true, args: ["--no-sandbox", "--disable-gpu"] });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 900 });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    await page.goto(base + "/", { waitUntil: "load" });
    await page.waitForFunction(() => document.getElementById("source").value.includes("outline"));
    const chosen = await page.evaluate(() => [document.getElementById("outline").value, document.getElementById("domain").value,
                                              document.getElementById("scene").value]);
    check(chosen.join(" ") === `${kitchen.outline} ${kitchen.domain} ${kitchen.scene}`, "the page offers the root's files: " + chosen.join(", "));
    await page.type("#binds", "machine=dishwasher");
    await page.type("#max-length", "100");
    await page.click("#plan");
    await page.waitForFunction(() => /satisfiable|unsatisfiable|unknown|error/.test(document.getElementById("verdict").textContent));
    const verdict = await page.$eval("#verdict", (v) => v.textContent);
    check(verdict.startsWith("satisfiable"), `the verdict: "${verdict}"`);
    const frame = await (await page.$("#viewer")).contentFrame();
    await frame.waitForSelector("#steps li[data-step]");
    const rows = await frame.$$eval("#steps li[data-step]", (li) => li.length);
    check(rows === cli.steps.length, `the viewer frame shows the plan's ${cli.steps.length} steps (${rows})`);
    if (screenshot) await page.screenshot({ path: screenshot });
    // An edit with a syntax error: the diagnostics name and mark its line.
    await page.evaluate(() => {
      const s = document.getElementById("source");
      s.value = s.value.replace("run(machine);", "run(machine;");
      s.dispatchEvent(new Event("input"));
    });
    await page.click("#check");
    await page.waitForSelector("#lines div.error");
    const marked = await page.$eval("#lines div.error", (d) => d.dataset.line);
    const out = await page.$eval("#output", (d) => d.textContent);
    check(out.includes(`${kitchen.outline}:${marked}:`) && out.includes("error:"), `an edited outline's error is shown and line ${marked} marked`);
    await page.click("#revert");
    await page.click("#wp-check");
    await page.waitForFunction(() => /obligation|wp:/.test(document.getElementById("verdict").textContent));
    const wp = await page.$eval("#output", (d) => d.textContent);
    check(wp.includes("loop 1") && !(await page.$eval("#viewer", (f) => !f.classList.contains("hidden"))),
          "wp --check shows the outline's obligations");
    check(errors.length === 0, "no console errors" + (errors.length ? ": " + errors.join("; ") : ""));
  } finally {
    await browser.close();
  }

  for (const [p, what] of [["../etc/passwd", "`..`"], ["/etc/passwd", "an absolute path"], ["escape.tp", "a symbolic link out"]]) {
    const res = await fetch(base + "/api/file?path=" + encodeURIComponent(p));
    const body = await res.json().catch(() => ({}));
    check(res.status === 403 && typeof body.error === "string", `${what} is refused with 403: ${body.error}`);
  }
  // fetch() may not set Host; the http module may.
  const forged = await new Promise((resolve) => require("http").get(
      { host: "127.0.0.1", port: server.port, path: "/api/files", headers: { Host: "evil.example:" + server.port } },
      (res) => { res.resume(); resolve(res.statusCode); }).on("error", () => resolve(0)));
  check(forged === 403, `a request addressed to another host is refused (${forged})`);
  const big = await post("/api/plan", null, JSON.stringify({ outline: "x".repeat(2 << 20) }));
  check(big.status === 413, `a 2 MiB body is refused (${big.status})`);
  const malformed = await post("/api/plan", null, "{not json");
  check(malformed.status === 400, `a malformed body is a 400 (${malformed.status})`);
  const missing = await post("/api/plan", { outline: "nowhere.tp", domain: "examples/kitchen/kitchen.tp" });
  check(missing.status === 404, `a missing file is a 404 (${missing.status})`);

  const slow = await (await post("/api/plan", { outline: kitchen.outline, domain: "big.tp", scene: "big.tp", max_length: 100000 })).json();
  check(slow.exit === 3 && slow.seconds < 10, `a plan over the time limit is answered as unknown (exit ${slow.exit}, ${slow.seconds.toFixed(1)} s)`);
  const alive = await fetch(base + "/api/files");
  check(alive.status === 200, "the server is still up after it");

  const answers = await Promise.all(Array.from({ length: 20 }, () => post("/api/plan", kitchen).then((r) => r.json())));
  const right = answers.filter((a) => a.exit === 0 && (a.stdout.match(/data-step=|"action"/g) || []).length >= 0 &&
                                      a.stdout.includes('"total_length":' + cli.total_length)).length;
  check(right === 20, `20 concurrent plans, all answered with the plan of length ${cli.total_length} (${right})`);

  const stopped = new Promise((resolve) => server.child.on("exit", (code, signal) => resolve({ code, signal })));
  server.child.kill("SIGTERM");
  const end = await Promise.race([stopped, new Promise((r) => setTimeout(() => r(null), 5000))]);
  check(end !== null && end.code === 0 && server.output().includes("stopped"), "SIGTERM stops the server cleanly");
  fs.rmSync(root, { recursive: true, force: true });
  if (failures) { console.log(`${failures} check(s) failed`); process.exit(1); }
  console.log("all serve checks passed");
}

main().catch((e) => { console.error(e); process.exit(1); });

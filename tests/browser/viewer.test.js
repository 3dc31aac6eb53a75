// The HTML viewer in a real browser: Debian's chromium, headless, driven by puppeteer-core.
//
//   node tests/browser/viewer.test.js --tampc build/src/cli/tampc [--screenshots DIR]
//
// Run from the repository root. It writes pages with `tampc --emit html` into a temporary
// folder, opens them from disk (as a user would) and checks what docs/viewer.md promises:
// no console errors, one step row per plan step, `#step=N` puts the robot at the base where step
// N leaves it (compared with the base's own circle in the drawing), play advances, the slider
// moves the state, a no-plan page shows its message, a world page draws the world. With
// --screenshots it also saves the worked example at its start, middle and end.
"use strict";
const { execFileSync, spawnSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const puppeteer = require("puppeteer-core");

const argv = process.argv.slice(2);
const option = (name) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : undefined; };
const tampc = path.resolve(option("--tampc") || "build/src/cli/tampc");
const shots = option("--screenshots");
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";

const kitchen = ["outlines/pack_process_store.tp", "--domain", "examples/kitchen/kitchen.tp",
                 "--scene", "examples/kitchen/tidy.tp", "--bind", "machine=dishwasher", "--max-length", "100"];
const breakfast = ["outlines/pack_process_store.tp", "--domain", "examples/kitchen/kitchen.tp",
                   "--scene", "examples/kitchen/breakfast.tp", "--bind", "machine=dishwasher", "--max-length", "100"];

let failures = 0;
function check(ok, what) {
  console.log((ok ? "ok   " : "FAIL ") + what);
  if (!ok) failures++;
}

function run(args, expectCode) {
  const r = spawnSync(tampc, args, { encoding: "utf-8" });
  if (r.status !== expectCode) throw new Error(`tampc ${args.join(" ")} exited ${r.status}: ${r.stderr}`);
  return r.stdout;
}

// The base where the robot stands after `n` steps of `plan`, replayed from the scene.
function robotAfter(plan, world, n) {
  let at = world.robot;
  for (const step of plan.steps.slice(0, n)) if (step.action === "move") at = step.route[step.route.length - 1];
  return at;
}

async function robotAndBase(page) {
  return page.evaluate(() => {
    const robot = document.getElementById("robot");
    const m = /translate\(([-\d.]+),([-\d.]+)\)/.exec(robot.getAttribute("transform"));
    const base = robot.getAttribute("data-base");
    const circle = document.querySelector(`#layer-bases [data-base="${base}"] circle`);
    return { x: Number(m[1]), y: Number(m[2]), base,
             cx: Number(circle.getAttribute("cx")), cy: Number(circle.getAttribute("cy")) };
  });
}

async function open(browser, file, hash = "") {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => { if (!r.url().startsWith("file:")) errors.push("network request " + r.url()); });
  await page.goto("file://" + file + hash, { waitUntil: "load" });
  return { page, errors };
}

async function main() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "tampc-viewer-"));
  const planFile = path.join(dir, "kitchen.html"), noPlanFile = path.join(dir, "breakfast.html");
  const worldFile = path.join(dir, "world.html");
  run([...kitchen, "--emit", "html", "-o", planFile], 0);
  run([...breakfast, "--emit", "html", "-o", noPlanFile], 1);
  run(["world", "--domain", "examples/kitchen/kitchen.tp", "--scene", "examples/kitchen/tidy.tp", "--emit", "html",
       "-o", worldFile], 0);
  const plan = JSON.parse(run([...kitchen, "--emit", "json"], 0));
  const world = JSON.parse(run(["world", "--domain", "examples/kitchen/kitchen.tp", "--scene",
                                "examples/kitchen/tidy.tp", "--emit", "json"], 0));
  const noPlan = JSON.parse(run([...breakfast, "--emit", "json"], 1));
  const n = plan.steps.length;

  const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
                                           args: ["--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"] });
  try {
    {
      const { page, errors } = await open(browser, planFile);
      const rows = await page.$$eval("#steps li[data-step]", (li) => li.map((x) => Number(x.dataset.step)));
      check(rows.length === n && rows.every((s, i) => s === i + 1), `${n} step rows numbered 1..${n} (got ${rows.length})`);
      const start = await robotAndBase(page);
      check(start.base === world.robot && start.x === start.cx && start.y === start.cy,
            `at the start the robot stands on its base ${world.robot}`);
      if (shots) await page.screenshot({ path: path.join(shots, "viewer-start.png") });
      await page.click("#play");
      await new Promise((r) => setTimeout(r, 2500));
      const played = await page.$eval("#slider", (s) => Number(s.value));
      check(played > 0, `play advances (after 2.5 s at step ${played})`);
      await page.click("#play");  // pause
      const k = Math.floor(n / 2);
      await page.$eval("#slider", (s, v) => { s.value = String(v); s.dispatchEvent(new Event("input")); }, k);
      const mid = await robotAndBase(page);
      const current = await page.$$eval("#steps li.current", (li) => li.map((x) => x.dataset.step));
      check(mid.base === robotAfter(plan, world, k) && mid.x === mid.cx && mid.y === mid.cy &&
            current.length === 1 && current[0] === String(k), `the slider at ${k} shows the state after step ${k}`);
      if (shots) await page.screenshot({ path: path.join(shots, "viewer-middle.png") });
      await page.keyboard.press("End");
      const end = await robotAndBase(page);
      check(end.base === robotAfter(plan, world, n), "End shows the final state");
      const processed = await page.$$eval(".object.processed", (o) => o.length);
      check(processed === world.objects.filter((o) => o.waiting).length, `every waiting object is drawn processed at the end (${processed})`);
      if (shots) await page.screenshot({ path: path.join(shots, "viewer-end.png") });
      check(errors.length === 0, "no console errors, no network requests" + (errors.length ? ": " + errors.join("; ") : ""));
      await page.close();
    }
    for (const k of [1, Math.floor(n / 3), n]) {
      const { page, errors } = await open(browser, planFile, `#step=${k}`);
      const at = await robotAndBase(page);
      const want = robotAfter(plan, world, k);
      check(at.base === want && at.x === at.cx && at.y === at.cy, `#step=${k} puts the robot at ${want} (got ${at.base})`);
      const current = await page.$$eval("#steps li.current", (li) => li.map((x) => x.dataset.step));
      check(current.length === 1 && current[0] === String(k), `#step=${k} highlights row ${k}`);
      check(errors.length === 0, `#step=${k}: no console errors`);
      await page.close();
    }
    {
      const { page, errors } = await open(browser, noPlanFile);
      const text = await page.$eval("body", (b) => b.innerText);
      check(text.includes(noPlan.reason), `the no-plan page shows the reason "${noPlan.reason}"`);
      const rows = await page.$$("#steps li");
      check(rows.length === 0, "the no-plan page has no step rows");
      check(errors.length === 0, "no-plan page: no console errors");
      if (shots) await page.screenshot({ path: path.join(shots, "viewer-noplan.png") });
      await page.close();
    }
    {
      const { page, errors } = await open(browser, worldFile);
      const slots = await page.$$eval("#layer-slots [data-slot]", (s) => s.length);
      const objects = await page.$$eval("#layer-objects [data-object]", (s) => s.length);
      check(slots === world.slots.length && objects === world.objects.length, `the world page draws ${slots} slots and ${objects} objects`);
      check(errors.length === 0, "world page: no console errors");
      await page.close();
    }
  } finally {
    await browser.close();
    fs.rmSync(dir, { recursive: true, force: true });
  }
  if (failures) { console.log(`${failures} check(s) failed`); process.exit(1); }
  console.log("all viewer checks passed");
}

main().catch((e) => { console.error(e); process.exit(1); });

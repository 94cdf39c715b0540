// The worker queue (www/compute.js) with a fake worker: a superseded
// analysis is ended once it has run RESTART_AFTER_MS (at once if it has,
// by a timer if it is younger and still running), a young one that
// finishes first is let finish, a waiting request is replaced by a newer
// one. The fake computes by timers of its own; the tests assert what
// happened and in which order, not how long it took.
import { test } from "node:test";
import assert from "node:assert/strict";
import { Computer } from "../../www/compute.js";

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/** A computer over fake workers: each analysis of `scenario` takes `durations[scenario]` ms. */
function fakeComputer(durations) {
  const log = { workers: [], events: [] };
  class FakeWorker {
    constructor() {
      this.terminated = false;
      this.timers = [];
      log.workers.push(this);
    }
    postMessage(message) {
      if (message.scenario === undefined) return;
      const { id, scenario } = message;
      log.events.push(`start ${scenario}`);
      // a scenario named "loop ..." sends its analysis without the
      // simulation half way (the core does so for a loop with spillover)
      if (scenario.startsWith("loop")) {
        this.timers.push(setTimeout(() => {
          if (this.terminated) return;
          log.events.push(`partial ${scenario}`);
          this.onmessage({ data: { id, partial: `${scenario} without simulation`, ms: durations[scenario] / 2 } });
        }, durations[scenario] / 2));
      }
      this.timers.push(setTimeout(() => {
        if (this.terminated) return;
        log.events.push(`done ${scenario}`);
        this.onmessage({ data: { id, ok: true, analysis: scenario, ms: durations[scenario] } });
      }, durations[scenario]));
    }
    terminate() {
      this.terminated = true;
      this.timers.forEach(clearTimeout);
      log.events.push("terminate");
    }
  }
  const computer = new Computer({ createWorker: () => new FakeWorker(), wasmModule: () => Promise.resolve("core") });
  return { computer, log };
}

test("a superseded analysis that has run 40 ms is ended at once, the newest started on a new worker", async () => {
  const { computer, log } = fakeComputer({ slow: 60000, next: 5 });
  const slow = computer.request("slow");
  await sleep(60);
  const next = computer.request("next");
  assert.equal(log.workers[0].terminated, true, "ended when the new request came");
  assert.deepEqual(await slow, { stale: true });
  const result = await next;
  assert.equal(result.ok, true);
  assert.equal(result.analysis, "next");
  assert.equal(log.workers.length, 2);
  assert.deepEqual(log.events, ["start slow", "terminate", "start next", "done next"]);
  computer.destroy();
});

test("a young analysis that finishes within 40 ms is let finish, and the newest runs after it on the same worker", async () => {
  const { computer, log } = fakeComputer({ quick: 5, next: 5 });
  const quick = computer.request("quick");
  await sleep(0);
  const next = computer.request("next");
  assert.equal((await quick).analysis, "quick", "not stale: it finished first");
  assert.equal((await next).analysis, "next");
  await sleep(60); // past the restart timer
  assert.equal(log.workers.length, 1);
  assert.deepEqual(log.events, ["start quick", "done quick", "start next", "done next"]);
  computer.destroy();
});

test("a young analysis still running at 40 ms is ended then, before it would have finished", async () => {
  const { computer, log } = fakeComputer({ long: 2000, next: 5 });
  const long = computer.request("long");
  await sleep(0);
  const next = computer.request("next");
  assert.equal(log.workers[0].terminated, false, "not at once: it is younger than 40 ms");
  assert.deepEqual(await long, { stale: true });
  assert.equal((await next).analysis, "next");
  assert.deepEqual(log.events, ["start long", "terminate", "start next", "done next"], "ended by the timer, not by finishing");
  computer.destroy();
});

test("a newer request replaces a waiting one, which resolves as stale", async () => {
  const { computer } = fakeComputer({ first: 20, second: 5, third: 5 });
  const first = computer.request("first");
  await sleep(0);
  const second = computer.request("second");
  const third = computer.request("third");
  assert.deepEqual(await second, { stale: true });
  assert.equal((await first).analysis, "first");
  assert.equal((await third).analysis, "third");
  computer.destroy();
});

test("a loop's analysis without its simulation reaches the request that asked, before its result", async () => {
  const { computer, log } = fakeComputer({ "loop a": 20 });
  const heard = [];
  const result = await computer.request("loop a", undefined, (partial) => heard.push(partial));
  assert.deepEqual(heard, [{ analysis: "loop a without simulation", ms: 10 }]);
  assert.equal(result.analysis, "loop a");
  assert.deepEqual(log.events, ["start loop a", "partial loop a", "done loop a"]);
  computer.destroy();
});

test("a superseded loop's partial analysis is never heard, the newest's is", async () => {
  const { computer } = fakeComputer({ "loop old": 60000, "loop new": 20 });
  const heard = [];
  const old = computer.request("loop old", undefined, (p) => heard.push(p.analysis));
  await sleep(60);
  const next = computer.request("loop new", undefined, (p) => heard.push(p.analysis));
  assert.deepEqual(await old, { stale: true });
  await next;
  assert.deepEqual(heard, ["loop new without simulation"]);
  computer.destroy();
});

// Runs analyses in a Web Worker, latest request first: while one runs, a
// newer request replaces any waiting one, and the running one, once it has
// run 40 ms, is ended (the worker restarted) so that the newest starts at
// once instead of waiting for superseded work. The running analysis
// reports its progress, and a loop with spillover its analysis without the
// simulation first (the verdict, in a fraction of the whole time). Validations (a scenario's refusal message
// without computing) go beside the queue. The wasm core is compiled once
// per page (platform.js) and handed to each worker.

import { createWorker, wasmModule } from "./platform.js";

const RESTART_AFTER_MS = 40;

const NO_CORE =
  "this browser cannot run the computation core (it needs WebAssembly with SIMD: Chrome or Edge 91+, Firefox 89+, Safari 16.4+)";

export class Computer {
  /** `platform`: where workers and the core come from (platform.js; a test's fakes). */
  constructor(platform = { createWorker, wasmModule }) {
    this.platform = platform;
    this.nextId = 1;
    this.running = null; // { id, resolve, started, scenario, onProgress, onPartial }
    this.waiting = null;
    this.validations = new Map();
    this.destroyed = false;
    this.spawn();
  }

  spawn() {
    let worker;
    try {
      worker = this.platform.createWorker();
    } catch (e) {
      this.worker = null;
      this.ready = Promise.reject(new Error(`cannot start a Web Worker here (${e.message})`));
      this.ready.catch(() => {});
      return;
    }
    this.worker = worker;
    worker.onmessage = (event) => this.receive(event.data);
    worker.onerror = (event) => {
      event.preventDefault();
      this.finish({ id: this.running && this.running.id, ok: false, message: `the computation failed: ${event.message || "worker error"}` });
    };
    this.ready = this.platform.wasmModule().then(
      (module) => worker.postMessage({ module }),
      (e) => {
        throw new Error(`${NO_CORE}: ${e instanceof Error ? e.message : e}`);
      },
    );
    this.ready.catch(() => {});
  }

  receive(message) {
    if (message.progress !== undefined) {
      if (this.running && message.id === this.running.id && this.running.onProgress) this.running.onProgress(message.progress);
      return;
    }
    if (message.partial !== undefined) {
      if (this.running && message.id === this.running.id && this.running.onPartial) this.running.onPartial({ analysis: message.partial, ms: message.ms });
      return;
    }
    const validation = this.validations.get(message.id);
    if (validation) {
      this.validations.delete(message.id);
      validation(message.message);
      return;
    }
    this.finish(message);
  }

  /**
   * Resolves with {ok, analysis, ms} or {ok: false, message}, or {stale:
   * true} if overtaken; `onProgress(fraction)` hears how far it is,
   * `onPartial({analysis, ms})` the analysis without its simulation where
   * the core sends one first (never after the result, never for a request
   * overtaken).
   */
  request(scenario, onProgress, onPartial) {
    return new Promise((resolve) => {
      const job = { id: this.nextId++, resolve, scenario, onProgress, onPartial };
      if (this.destroyed) return resolve({ stale: true });
      if (!this.running) return this.start(job);
      if (this.waiting) this.waiting.resolve({ stale: true });
      this.waiting = job;
      this.supersede();
    });
  }

  /**
   * Ends a running analysis that a newer request superseded: at once when
   * it has run RESTART_AFTER_MS, else when it reaches that age unless it
   * finished first (a quick analysis is let finish rather than pay for a
   * worker's restart).
   */
  supersede() {
    const job = this.running;
    if (!job || !this.waiting) return;
    const age = performance.now() - job.started;
    if (age < RESTART_AFTER_MS) {
      clearTimeout(this.restartTimer);
      this.restartTimer = setTimeout(() => this.running === job && this.supersede(), RESTART_AFTER_MS - age);
      return;
    }
    if (this.worker) this.worker.terminate();
    for (const done of this.validations.values()) done(undefined);
    this.validations.clear();
    job.resolve({ stale: true });
    this.running = null;
    this.spawn();
    const next = this.waiting;
    this.waiting = null;
    this.start(next);
  }

  /** The refusal message of a scenario (undefined when valid), without computing. */
  validate(scenario) {
    return new Promise((resolve) => {
      if (this.destroyed) return resolve(undefined);
      const id = this.nextId++;
      this.validations.set(id, resolve);
      const worker = this.worker;
      this.ready.then(
        () => worker === this.worker && worker.postMessage({ id, validate: scenario }),
        (e) => {
          this.validations.delete(id);
          resolve(e.message);
        },
      );
    });
  }

  /** True while a computation runs; `elapsed` in ms. */
  get busy() {
    return this.running !== null;
  }

  get elapsed() {
    return this.running ? performance.now() - this.running.started : 0;
  }

  start(job) {
    job.started = performance.now();
    this.running = job;
    const worker = this.worker;
    this.ready.then(
      () => {
        if (this.running === job && this.worker === worker) worker.postMessage({ id: job.id, scenario: job.scenario });
      },
      (e) => this.finish({ id: job.id, ok: false, message: e.message }),
    );
  }

  finish(message) {
    const job = this.running;
    if (!job || message.id !== job.id) return;
    this.running = null;
    job.resolve(message);
    if (this.waiting) {
      const next = this.waiting;
      this.waiting = null;
      this.start(next);
    }
  }

  /** Ends the worker; pending requests resolve as stale. */
  destroy() {
    this.destroyed = true;
    clearTimeout(this.restartTimer);
    if (this.worker) this.worker.terminate();
    this.worker = null;
    for (const job of [this.running, this.waiting]) if (job) job.resolve({ stale: true });
    for (const done of this.validations.values()) done(undefined);
    this.validations.clear();
    this.running = null;
    this.waiting = null;
  }
}

// Runs analyses in a Web Worker, latest request first: while one runs, a
// newer request replaces any waiting one; if the running one is slow, the
// worker is restarted so the newest request starts at once.

const RESTART_AFTER_MS = 400;

export class Computer {
  constructor(workerUrl = new URL("./worker.js", import.meta.url)) {
    this.workerUrl = workerUrl;
    this.nextId = 1;
    this.running = null; // { id, resolve, started, scenario }
    this.waiting = null;
    this.spawn();
  }

  spawn() {
    this.worker = new Worker(this.workerUrl, { type: "module" });
    this.worker.onmessage = (event) => this.finish(event.data);
    this.worker.onerror = (event) => {
      event.preventDefault();
      this.finish({ id: this.running && this.running.id, ok: false, message: `the computation failed: ${event.message || "worker error"}` });
    };
  }

  /** Resolves with {ok, analysis, ms} or {ok: false, message}, or {stale: true} if overtaken. */
  request(scenario) {
    return new Promise((resolve) => {
      const job = { id: this.nextId++, resolve, scenario };
      if (!this.running) return this.start(job);
      if (this.waiting) this.waiting.resolve({ stale: true });
      this.waiting = job;
      if (performance.now() - this.running.started > RESTART_AFTER_MS) {
        this.worker.terminate();
        this.running.resolve({ stale: true });
        this.running = null;
        this.spawn();
        const next = this.waiting;
        this.waiting = null;
        this.start(next);
      }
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
    this.worker.postMessage({ id: job.id, scenario: job.scenario });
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
}

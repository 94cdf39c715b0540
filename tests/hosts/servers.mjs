// Notebook servers for the host tests, started from the project's virtual
// environment (.venv, scripts/setup.sh) on 127.0.0.1 and stopped after.

import { spawn } from "node:child_process";
import { setTimeout as sleep } from "node:timers/promises";
import { root } from "../browser.mjs";

export const venv = `${root}.venv/bin/`;

/** Starts `command args` and resolves once `url` answers (status < 500). */
export async function start(command, args, { cwd, url, timeout = 120000 }) {
  const log = [];
  const child = spawn(command, args, { cwd, stdio: ["ignore", "pipe", "pipe"], env: { ...process.env, PYTHONUNBUFFERED: "1" } });
  child.stdout.on("data", (d) => log.push(String(d)));
  child.stderr.on("data", (d) => log.push(String(d)));
  let exited = null;
  child.once("exit", (code) => (exited = code));
  const deadline = Date.now() + timeout;
  for (;;) {
    if (exited !== null) throw new Error(`${command} exited ${exited}:\n${log.join("")}`);
    try {
      const response = await fetch(url);
      if (response.status < 500) break;
    } catch {
      // not listening yet
    }
    if (Date.now() > deadline) {
      child.kill();
      throw new Error(`${command} did not answer at ${url} within ${timeout / 1000} s:\n${log.join("")}`);
    }
    await sleep(250);
  }
  return {
    log,
    async stop() {
      if (exited !== null) return;
      child.kill("SIGTERM");
      for (let i = 0; i < 40 && exited === null; i++) await sleep(100);
      if (exited === null) child.kill("SIGKILL");
    },
  };
}

/** Only requests to the server itself and the page's own blob:/data: URLs are expected. */
export function isLocal(url, origin) {
  return url.startsWith(origin) || url.startsWith("blob:") || url.startsWith("data:") || url.startsWith("ws://127.0.0.1");
}

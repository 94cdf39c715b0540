/** A signal u(t) of the scenario's inputs (contract.md). */
export type Signal =
  | { kind: "zero" }
  | { kind: "sine"; amplitude?: number; omega?: number; phase?: number }
  | { kind: "step"; amplitude?: number; at?: number };

export type Sensor =
  | { kind: "displacement"; at?: number }
  | { kind: "strain"; at: number }
  | { kind: "strain_patch"; from: number; to: number };

export interface Actuator { kind: "piezo_patch"; from: number; to: number }

/** One value for every mode, or one per mode. */
export type PerMode = number | number[];

/** The scenario of contract.md: every field optional, defaults = the paper's section 7. */
export interface Scenario {
  beam?: {
    l?: number; l0?: number; E?: number; I?: number; rho?: number; m?: number; kappa?: number;
    /** Rayleigh damping: 2 zeta_j omega_j = alpha + beta lambda_j */
    damping?: { alpha?: number; beta?: number };
  };
  modes?: number;
  sensors?: Sensor[];
  actuators?: Actuator[];
  observer?: { gamma?: number | number[] };
  input?: { force?: Signal; torques?: Signal[] };
  initial?: { q?: PerMode; p?: PerMode; q_hat?: PerMode; p_hat?: PerMode };
  simulation?: false | {
    horizon?: number; samples?: number; plant_modes?: number;
    field?: { points?: number; every?: number };
  };
  output?: { galerkin?: boolean; shapes?: number; modal_series?: boolean };
  design?: {
    tuning?: boolean | { from?: number; to?: number; points?: number };
    placement?: boolean | { points?: number };
    kalman?: boolean | { process?: number; measurement?: number | number[]; seed?: number };
  };
  /** Observer-based feedback u = u_ext - K z_hat (docs/scenario.md). */
  control?:
    | { kind: "lqr"; state_weight?: number; input_weight?: number | number[] }
    | { kind: "gain"; K: number[][] };
  /** The frequency response on a log grid of omega (rad/s). */
  frequency?: boolean | { from?: number; to?: number; points?: number };
}

/** A complex response over `frequency.omega`. */
export interface Response { re: Float64Array; im: Float64Array }

export interface ModeReport {
  index: number; lambda: number; omega: number; hz: number; w_l0: number;
  c: number[]; b: number[];
  kind: "coupled" | "node" | "coincident" | "bare";
  margin: number; observed: boolean; decay_rate: number; zeta: number;
}

/**
 * The simulated series. The rows of each `Float64Array[]` field are views
 * of one ArrayBuffer per field (transfer each buffer once; copy a row with
 * `row.slice()`).
 */
export interface SimulationResult {
  t: Float64Array; error_norm2: Float64Array; lyapunov: Float64Array;
  deflection_error2: Float64Array;
  mode_error_energy: Float64Array[];
  q: Float64Array[]; p: Float64Array[]; q_hat: Float64Array[]; p_hat: Float64Array[];
  y: Float64Array[]; y_hat: Float64Array[];
  field?: { x: Float64Array; t: Float64Array; w: Float64Array[]; w_hat: Float64Array[] };
  /** with `control`: the applied inputs, the plant's energy with and without feedback */
  u?: Float64Array[]; energy?: Float64Array; open_loop_energy?: Float64Array; propagation?: "eigenvectors" | "exponential";
}

/** The analysis of contract.md. */
export interface Analysis {
  eigenvalues: number[];
  pinned_eigenvalues: number[];
  body_eigenvalue: number | null;
  modes: ModeReport[];
  galerkin?: { A: number[][]; B: number[][]; C: number[][] };
  observability: {
    observable: boolean; rank: number; dimension: number;
    unobservable_modes: number[]; distinct_eigenvalues: boolean;
    weakest_margin: number; weakest_mode: number;
  };
  observer: {
    F: number[][]; gamma: number[]; error_eigenvalues: [number, number][];
    slowest_decay_rate: number; slowest_mode: number; method: "secular" | "dense";
  };
  simulation?: SimulationResult;
  shapes?: { x: number[]; w: number[][]; ddw: number[][] };
  tuning?: {
    scale: number[]; slowest_decay_rate: (number | null)[]; slowest_mode: number[];
    best_scale: number; best_gamma: number[]; best_rate: number; best_mode: number; base_rate: number;
    why: { mode: number; rate: number; rate_estimate: number; margin: number[]; nearest_node: (number | null)[]; text: string };
  };
  placement?: { x: number[]; displacement: number[][]; strain: number[][] };
  kalman?: {
    L: number[][]; error_eigenvalues: [number, number][]; slowest_decay_rate: number;
    residual: number; method: "secular" | "sign";
    simulation?: { seed: number; error_norm2: number[]; paper_error_norm2: number[]; noise: number[][] };
  };
  control?: {
    K: number[][]; closed_loop_eigenvalues: [number, number][]; open_loop_eigenvalues: [number, number][];
    slowest_decay_rate: number; stable: boolean; verdict: "stable" | "unstable" | "marginal"; rounding: number;
    spillover_modes: { mode: number; open_loop: [number, number]; closed_loop: [number, number]; shift: number }[];
    residual: number | null; method: "secular" | "sign" | "given" | "none"; uncontrollable_modes: number[];
    loop_method: "separation" | "open" | "structure" | "dense";
  };
  /** [sensor][input]: the continuum, the N-mode model, the loop (with control) */
  frequency?: {
    omega: Float64Array; exact: Response[][]; galerkin: Response[][];
    zeros: number[][][]; poles: number[]; closed_loop?: Response[][];
  };
  notes: string[];
}

//! Every limit on what a request can make big, in one place. The OpenAPI document and the
//! README quote these.

/// Most interpolation points (waypoints) in a path.
pub const MAX_WAYPOINTS: usize = 64;
/// Largest population.
pub const MAX_POPULATION: usize = 10_000;
/// Most iterations.
pub const MAX_ITERATIONS: usize = 100_000;
/// Largest population × iterations (objective evaluations) one plan may ask for.
pub const MAX_EVALUATIONS: u64 = 5_000_000;
/// Most spheres in one request.
pub const MAX_OBSTACLES: usize = 1_000;
/// Most samples in one workspace sweep.
pub const MAX_WORKSPACE_SAMPLES: usize = 1_000_000;
/// Most plan requests in one batch.
pub const MAX_BATCH: usize = 32;
/// Most benchmark runs per scenario × algorithm cell.
pub const MAX_BENCH_RUNS: usize = 100;
/// Most objective evaluations one benchmark may spend in all (scenarios × algorithms × runs ×
/// population × (iterations + 1)); the default Table 2 bench spends 7,236,000.
pub const MAX_BENCH_EVALUATIONS: u64 = 50_000_000;
/// Smallest trajectory sample period (s).
pub const MIN_DT: f64 = 0.001;
/// Largest trajectory sample period (s).
pub const MAX_DT: f64 = 1.0;
/// Most trajectory samples returned.
pub const MAX_TRAJECTORY_POINTS: usize = 100_000;
/// Most trajectory samples one batch answer holds, over all its items (2 × [`MAX_TRAJECTORY_POINTS`]).
pub const MAX_BATCH_TRAJECTORY_POINTS: usize = 2 * MAX_TRAJECTORY_POINTS;
/// Largest coordinate magnitude accepted in a point or sphere (mm): ±100 m.
pub const MAX_COORDINATE_MM: f64 = 100_000.0;
/// Most IK solutions returned when every `±2π` variant is asked for.
pub const MAX_IK_SOLUTIONS: usize = 512;
/// Smallest scaled joint velocity limit (`max_velocity` × `velocity_scaling`, rad/s).
pub const MIN_JOINT_VELOCITY: f64 = 1e-6;
/// Smallest scaled joint acceleration limit (`max_acceleration` × `acceleration_scaling`, rad/s²).
pub const MIN_JOINT_ACCELERATION: f64 = 1e-6;
/// Most mesh triangles in one request, over every mesh obstacle.
pub const MAX_TRIANGLES: usize = 100_000;
/// Most problems in one MotionBenchMaker run (`POST /v1/benchmarks` with `problems`).
pub const MAX_MBM_PROBLEMS: usize = 1_000;
/// Largest request head (request line + headers) in bytes; beyond that hyper answers 431.
pub const MAX_HEADER_BYTES: usize = 64 * 1024;
/// Largest length (mm) accepted anywhere in an arm description: ±10 m.
pub const MAX_LENGTH_MM: f64 = 10_000.0;

//! The metrics registry behind `GET /metrics`: Prometheus text (format 0.0.4) written by
//! `prometheus-client`. Requests by route and status, request latency by route, plan duration, refusals (connections at the cap,
//! answers too large, requests the client hung up on), jobs by state, queue depth, busy workers.

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::encoding::prometheus_text::encode;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::Histogram;
use prometheus_client::registry::Registry;

use crate::jobs::redis::ReplicaFigure;
use crate::jobs::{JobStatus, PoolStats, StatusCounts};

/// Upper bounds of the plan-duration histogram buckets (s).
pub const PLAN_SECONDS_BUCKETS: [f64; 12] = [0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0];
/// Upper bounds of the request-latency histogram buckets (s): 1 ms to 2 min.
pub const REQUEST_SECONDS_BUCKETS: [f64; 14] =
    [0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0, 30.0, 120.0];

/// Labels of one answered request.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RequestLabels {
    method: String,
    route: String,
    status: u16,
}

/// A route template label.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RouteLabels {
    route: String,
}

/// Where a hung-up request was: waiting in the queue or running on a worker.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct StageLabels {
    stage: &'static str,
}

/// The counters the service keeps, in one `prometheus-client` registry.
pub struct Metrics {
    registry: Registry,
    requests: Family<RequestLabels, Counter>,
    latency: Family<RouteLabels, Histogram, fn() -> Histogram>,
    plan_seconds: Histogram,
    connections_refused: Counter,
    answers_too_large: Family<RouteLabels, Counter>,
    hung_up: Family<StageLabels, Counter>,
}

fn request_histogram() -> Histogram {
    Histogram::new(REQUEST_SECONDS_BUCKETS)
}

impl Default for Metrics {
    fn default() -> Self {
        let mut registry = Registry::default();
        let requests = Family::<RequestLabels, Counter>::default();
        registry.register(
            "eyrie_http_requests",
            "HTTP requests answered, by method, route and status",
            requests.clone(),
        );
        let latency = Family::<RouteLabels, Histogram, fn() -> Histogram>::new_with_constructor(request_histogram);
        registry.register(
            "eyrie_http_request_duration_seconds",
            "Time from a request's arrival to its answer's head, by route template",
            latency.clone(),
        );
        let plan_seconds = Histogram::new(PLAN_SECONDS_BUCKETS);
        registry.register(
            "eyrie_plan_duration_seconds",
            "Wall-clock time of one plan on a worker",
            plan_seconds.clone(),
        );
        let connections_refused = Counter::default();
        registry.register(
            "eyrie_connections_refused",
            "Connections closed at once: the connection cap was reached",
            connections_refused.clone(),
        );
        let answers_too_large = Family::<RouteLabels, Counter>::default();
        registry.register(
            "eyrie_answers_refused_for_size",
            "Requests refused before planning because their answer would exceed a size bound (samples)",
            answers_too_large.clone(),
        );
        let hung_up = Family::<StageLabels, Counter>::default();
        registry.register(
            "eyrie_requests_hung_up",
            "Plans whose client hung up before the answer, by stage (queued: slot freed at once; running: stopped)",
            hung_up.clone(),
        );
        Self { registry, requests, latency, plan_seconds, connections_refused, answers_too_large, hung_up }
    }
}

impl Metrics {
    /// Counts one answered request and its latency (s) under the route template `route`.
    pub fn record_request(&self, method: &str, route: &str, status: u16, seconds: f64) {
        let labels = RequestLabels { method: method.to_owned(), route: route.to_owned(), status };
        self.requests.get_or_create(&labels).inc();
        self.latency.get_or_create(&RouteLabels { route: route.to_owned() }).observe(seconds);
    }

    /// Records one plan's wall-clock time (s), sync or job.
    pub fn observe_plan_seconds(&self, seconds: f64) {
        self.plan_seconds.observe(seconds.max(0.0));
    }

    /// Counts one connection closed at once because the connection cap was reached.
    pub fn count_connection_refused(&self) {
        self.connections_refused.inc();
    }

    /// Connections refused so far (connection cap reached).
    pub fn connections_refused(&self) -> u64 {
        self.connections_refused.get()
    }

    /// Counts one request on `route` refused because its answer would be too large.
    pub fn count_answer_too_large(&self, route: &str) {
        self.answers_too_large.get_or_create(&RouteLabels { route: route.to_owned() }).inc();
    }

    /// Counts one plan whose client hung up; `running` tells whether it had started.
    pub fn count_hung_up(&self, running: bool) {
        self.hung_up.get_or_create(&StageLabels { stage: if running { "running" } else { "queued" } }).inc();
    }

    /// Plans whose client hung up so far, in the queue (`running` false) or running.
    pub fn hung_up(&self, running: bool) -> u64 {
        self.hung_up.get_or_create(&StageLabels { stage: if running { "running" } else { "queued" } }).get()
    }

    /// Requests answered so far with `status` on `route`, for `method`.
    pub fn requests_with_method(&self, method: &str, route: &str, status: u16) -> u64 {
        self.requests.get_or_create(&RequestLabels { method: method.to_owned(), route: route.to_owned(), status }).get()
    }

    /// Requests answered so far with `status` on `route`, `GET`, `POST`, `PUT` and `DELETE`.
    pub fn requests_with(&self, route: &str, status: u16) -> u64 {
        ["GET", "POST", "PUT", "DELETE"].iter().map(|m| self.requests_with_method(m, route, status)).sum()
    }

    /// The text exposition: the kept counters, then gauges read now (jobs, pool, Redis replica).
    pub fn render(&self, pool: &PoolStats, counts: &StatusCounts, replica: &[ReplicaFigure]) -> String {
        let mut now = Registry::default();
        #[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
        struct StateLabels {
            state: &'static str,
        }
        let jobs = Family::<StateLabels, Gauge>::default();
        for status in JobStatus::ALL {
            jobs.get_or_create(&StateLabels { state: status.as_str() }).set(gauge_value(counts.get(status)));
        }
        now.register("eyrie_jobs", "Jobs in the store, by state", jobs);
        let gauges = [
            ("eyrie_queue_depth", "Tasks waiting for a worker", pool.queued),
            ("eyrie_queue_capacity", "Most tasks that may wait for a worker", pool.queue_capacity),
            ("eyrie_workers_busy", "Workers running a task", pool.busy),
            ("eyrie_workers", "Worker threads", pool.workers),
        ];
        for (name, help, value) in gauges {
            let gauge = Gauge::<i64>::default();
            gauge.set(gauge_value(value));
            now.register(name, help, gauge);
        }
        let abandoned: Counter = Counter::default();
        abandoned.inc_by(pool.abandoned);
        now.register("eyrie_queue_abandoned", "Queued tasks dropped unrun because their client hung up", abandoned);
        #[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
        struct ReplicaLabels {
            replica: String,
        }
        for figure in replica {
            let labels = ReplicaLabels { replica: figure.replica.clone() };
            if figure.counter {
                let family = Family::<ReplicaLabels, Counter>::default();
                family.get_or_create(&labels).inc_by(figure.value.max(0.0) as u64);
                now.register(figure.name, figure.help, family);
            } else {
                let family = Family::<ReplicaLabels, Gauge<f64, std::sync::atomic::AtomicU64>>::default();
                family.get_or_create(&labels).set(figure.value);
                now.register(figure.name, figure.help, family);
            }
        }
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = encode(&mut out, &self.registry);
        let _ = encode(&mut out, &now);
        out
    }
}

fn gauge_value(n: usize) -> i64 {
    i64::try_from(n).unwrap_or(i64::MAX)
}

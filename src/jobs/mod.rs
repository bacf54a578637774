//! Jobs: job model, bounded store, bounded worker pool, cancellation.

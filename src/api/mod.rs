//! HTTP API: one file per resource, merged once in `app`.

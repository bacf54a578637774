//! The API's one error shape: the error type every handler returns, the error responses each
//! route documents, and the answers the HTTP layer gives before any handler runs.

pub mod api_error;
pub mod http;
pub mod responses;
